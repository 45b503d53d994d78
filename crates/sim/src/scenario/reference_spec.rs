//! `[reference]`: z_d(t) with its derivatives, ψ_d(t) and the propeller set-point.

use super::*;

/// The desired trajectory and set-points.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSpec {
    /// z_d(t).
    pub depth: DepthTrajectory,
    /// ψ_d(t).
    pub heading: crate::heading::HeadingReference,
    /// Propeller command \[rpm\].
    pub n_d: f64,
}

impl ReferenceSpec {
    /// The reference at time `t`.
    pub fn sample(&self, t: f64) -> Reference {
        let (psi_d, r_d) = self.heading.sample(t);
        Reference {
            z_d: self.depth.sample(t),
            psi_d,
            r_d,
            n_d: self.n_d,
        }
    }
}

/// `[reference]`; the initial heading is held when no heading is given, and a waypoint path
/// starts at the initial position.
pub(super) fn reference(
    src: &TomlSource,
    f: &ScenarioFile,
    initial: &PlantState,
) -> Result<ReferenceSpec> {
    let r = &f.reference;
    match &r.depth {
        DepthTrajectory::Constant { z } => {
            src.finite("reference.depth.z", *z)?;
        }
        DepthTrajectory::Step { z0, z1, t_step } => {
            src.finite("reference.depth.z0", *z0)?;
            src.finite("reference.depth.z1", *z1)?;
            src.non_negative("reference.depth.t_step", *t_step)?;
        }
        DepthTrajectory::Ramp {
            z0,
            z_end,
            rate,
            t_start,
        } => {
            src.finite("reference.depth.z0", *z0)?;
            src.finite("reference.depth.z_end", *z_end)?;
            src.positive("reference.depth.rate", *rate)?;
            src.non_negative("reference.depth.t_start", *t_start)?;
        }
        DepthTrajectory::Sines { offset, terms } => {
            src.finite("reference.depth.offset", *offset)?;
            for (i, s) in terms.iter().enumerate() {
                src.finite(&format!("reference.depth.terms.{i}.amplitude"), s.amplitude)?;
                src.non_negative(&format!("reference.depth.terms.{i}.omega"), s.omega)?;
                src.finite(&format!("reference.depth.terms.{i}.phase"), s.phase)?;
            }
            crate::reference::check_sines_finite(*offset, terms).map_err(|(i, order)| {
                src.invalid(
                    &format!("reference.depth.terms.{i}.omega"),
                    terms[i].omega,
                    &format!(
                        "makes the {order} of z_d overflow (sum of |a| omega^k is not finite)"
                    ),
                )
            })?;
        }
        DepthTrajectory::Paper {} => {}
    }
    let (shallowest, _) = r.depth.extreme_depths();
    if shallowest < 0.0 {
        return Err(src.invalid(
            "reference.depth",
            shallowest,
            "reaches above the surface (z_d < 0; z is positive down)",
        ));
    }
    Ok(ReferenceSpec {
        depth: r.depth.clone(),
        heading: crate::heading::reference(
            src,
            r.psi_deg,
            r.heading.as_ref(),
            [initial.eta[0], initial.eta[1]],
            initial.eta[5],
        )?,
        n_d: src.in_range("reference.rpm", r.rpm, -1e5, 1e5)?,
    })
}
