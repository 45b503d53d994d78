//! Random dispersions: a distribution per key, drawn per run from the run's own stream.

use super::*;

/// One dispersed key, validated (a `keys = [...]` entry gives one per key).
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Where it applies.
    pub key: KeyPath,
    /// What it draws.
    pub dist: Distribution,
    /// The `dispersion.N` entry it came from (for error locations).
    pub entry: usize,
    /// Reuses the previous draw's random numbers (`linked = true`).
    pub linked: bool,
}

/// Uniform in [0, 1) from the top 53 bits.
pub(super) fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

pub(super) fn dispersion(
    src: &TomlSource,
    d: usize,
    disp: &Dispersion,
    scen: &toml::Value,
    veh: &toml::Value,
) -> Result<Vec<Draw>> {
    let here = format!("dispersion.{d}");
    let keys = dispersion_keys(src, &here, d, disp)?;
    let mut out = Vec::with_capacity(keys.len());
    for (j, (where_, k)) in keys.into_iter().enumerate() {
        let key = KeyPath::parse(&k).map_err(|m| src.invalid(&where_, format!("{k:?}"), &m))?;
        let key = key.resolve_flat_gains(scen);
        let root = match key.target {
            Target::Scenario => scen,
            Target::Vehicle => veh,
        };
        let base = get(root, &key.parts);
        let at = KeyAt {
            here: &here,
            where_: &where_,
            key: &k,
        };
        out.push(Draw {
            key,
            dist: distribution(src, &at, disp, base)?,
            entry: d,
            linked: disp.linked && (j > 0 || disp.keys.is_none()),
        });
    }
    Ok(out)
}

/// The keys of dispersion `d` with where each is written, after checking that it names keys
/// and exactly one distribution.
fn dispersion_keys(
    src: &TomlSource,
    here: &str,
    d: usize,
    disp: &Dispersion,
) -> Result<Vec<(String, String)>> {
    let keys = match (&disp.key, &disp.keys) {
        (Some(k), None) => vec![(format!("{here}.key"), k.clone())],
        (None, Some(ks)) if !ks.is_empty() => ks
            .iter()
            .enumerate()
            .map(|(j, k)| (format!("{here}.keys.{j}"), k.clone()))
            .collect(),
        _ => {
            return Err(src.invalid(
                here,
                "{..}",
                "needs exactly one of `key` or a non-empty `keys`",
            ));
        }
    };
    // `linked` on a single `key` shares the previous dispersion's draw (e.g. the same option
    // of two `choice`s); there must be one.
    if disp.linked && disp.keys.is_none() && d == 0 {
        return Err(src.invalid(
            &format!("{here}.linked"),
            true,
            "needs `keys` (several keys sharing one draw) or a dispersion before it",
        ));
    }
    let n_dist = [
        disp.uniform.is_some(),
        disp.normal.is_some(),
        disp.relative.is_some(),
        disp.horizontal_speed.is_some(),
        disp.choice.is_some(),
    ]
    .iter()
    .filter(|b| **b)
    .count();
    if n_dist != 1 {
        return Err(src.invalid(
            here,
            format!("{n_dist} distributions"),
            "needs exactly one of `uniform`, `normal`, `relative`, `horizontal_speed` or `choice`",
        ));
    }
    Ok(keys)
}

/// Where a dispersed key is written: the dispersion (`dispersion.N`), the key's own place
/// (`dispersion.N.key`, `dispersion.N.keys.J`) and the key.
struct KeyAt<'a> {
    here: &'a str,
    where_: &'a str,
    key: &'a str,
}

impl KeyAt<'_> {
    /// The error for this key: it is written at `where_`, its value shown is the key.
    fn invalid(&self, src: &TomlSource, message: &str) -> crate::Error {
        src.invalid(self.where_, format!("{:?}", self.key), message)
    }
}

/// The distribution a dispersion gives one key whose base value is `base`, checked.
fn distribution(
    src: &TomlSource,
    at: &KeyAt,
    disp: &Dispersion,
    base: Option<&toml::Value>,
) -> Result<Distribution> {
    let here = at.here;
    let base_float = || match base {
        Some(toml::Value::Float(f)) => Ok(*f),
        Some(other) => Err(at.invalid(
            src,
            &format!(
                "is a {} in the base scenario; dispersions need a float",
                other.type_str()
            ),
        )),
        None => Err(at.invalid(
            src,
            "has no value in the base scenario (a misspelt key, or an optional key: \
                 give it a value in the base or use `uniform`)",
        )),
    };
    let dist = if let Some([lo, hi]) = disp.uniform {
        src.finite(&format!("{here}.uniform.0"), lo)?;
        src.finite(&format!("{here}.uniform.1"), hi)?;
        if lo >= hi {
            return Err(src.invalid(
                &format!("{here}.uniform.1"),
                hi,
                &format!("must be > lo = {lo}"),
            ));
        }
        Distribution::Uniform { lo, hi }
    } else if let Some(n) = disp.normal {
        let std = src.positive(&format!("{here}.normal.std"), n.std)?;
        let mean = match n.mean {
            Some(m) => src.finite(&format!("{here}.normal.mean"), m)?,
            None => base_float()?,
        };
        Distribution::Normal { mean, std }
    } else if let Some(pct) = disp.relative {
        let pct = src.finite(&format!("{here}.relative"), pct)?;
        if pct <= 0.0 || pct >= 100.0 {
            return Err(src.invalid(
                &format!("{here}.relative"),
                pct,
                "must be a percentage in (0, 100): 100 % or more can flip a coefficient's sign",
            ));
        }
        let b = base_float()?;
        if b == 0.0 {
            return Err(at.invalid(
                src,
                "is 0 in the base scenario: a relative dispersion cannot vary it",
            ));
        }
        Distribution::Relative {
            base: b,
            frac: pct / 100.0,
        }
    } else if let Some(speeds) = disp.horizontal_speed {
        horizontal(src, at, speeds, base)?
    } else if let Some(options) = &disp.choice {
        choice(src, here, options)?
    } else {
        unreachable!("exactly one distribution checked above")
    };
    Ok(dist)
}

/// A horizontal current of speed in `[lo, hi]` from any direction, on a 3-vector key.
fn horizontal(
    src: &TomlSource,
    at: &KeyAt,
    [lo, hi]: [f64; 2],
    base: Option<&toml::Value>,
) -> Result<Distribution> {
    let here = at.here;
    let k0 = format!("{here}.horizontal_speed.0");
    let lo = src.in_range(&k0, lo, 0.0, 5.0)?;
    let hi = src.in_range(&format!("{here}.horizontal_speed.1"), hi, 0.0, 5.0)?;
    if lo >= hi {
        return Err(src.invalid(
            &format!("{here}.horizontal_speed.1"),
            hi,
            &format!("must be > {lo}"),
        ));
    }
    match base {
        Some(toml::Value::Array(a)) if a.len() == 3 => {}
        _ => {
            return Err(at.invalid(
                src,
                "horizontal_speed needs a 3-vector key such as `environment.current_ned`",
            ));
        }
    }
    Ok(Distribution::Horizontal { lo, hi })
}

/// One of `options` (tables whose `{ uniform = [..] }` templates draw their own values).
fn choice(src: &TomlSource, here: &str, options: &[toml::Value]) -> Result<Distribution> {
    if options.is_empty() || options.len() > MAX_CHOICES {
        return Err(src.invalid(
            &format!("{here}.choice"),
            options.len(),
            &format!("must list 1 to {MAX_CHOICES} options"),
        ));
    }
    for (c, o) in options.iter().enumerate() {
        check_templates(o).map_err(|m| src.invalid(&format!("{here}.choice.{c}"), "{..}", &m))?;
    }
    Ok(Distribution::Choice(options.to_vec()))
}

impl Plan {
    /// The dispersed values of run `i`, drawn from stream `i` of the master seed.
    pub fn draw_values(&self, i: u64) -> Assignments {
        if self.draws.is_empty() {
            return Vec::new();
        }
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&self.seed.to_le_bytes());
        let mut rng = ChaCha8Rng::from_seed(key);
        // Paired: every grid point draws the same cases (run r of each point, stream r).
        rng.set_stream(if self.paired {
            i % self.runs_per_point
        } else {
            i
        });
        let mut out = Vec::with_capacity(self.draws.len());
        let mut u = [0.0; 2];
        // Row r of the grid point's design (one design for all points when paired).
        let (r, n) = (i % self.runs_per_point, self.runs_per_point);
        let point = if self.paired {
            0
        } else {
            i / self.runs_per_point + 1
        };
        let design = self.seed ^ point.wrapping_mul(0xD6E8_FEB8_6659_FD93);
        let factors = self.draws.iter().filter(|d| !d.linked).count();
        let n_base = n / (factors as u64 + 2);
        // Saltelli: each factor draws from its own stream (see `sampling`), also inside a
        // `choice` option; otherwise everything comes from the run's stream.
        let mut factor_rng: Option<ChaCha8Rng> = None;
        let (mut dim, mut factor) = (0, 0);
        for d in &self.draws {
            if !d.linked {
                if self.sampling == Sampling::Saltelli {
                    let (m, from_b) = sampling::saltelli_source(r, n_base, factor);
                    let mut f = ChaCha8Rng::from_seed(key);
                    f.set_stream(sampling::saltelli_stream(point, m, factor, from_b));
                    let first = if from_b { 2 * factors } else { 0 } + 2 * factor;
                    u = [unit(&mut f), unit(&mut f)];
                    for (c, v) in u.iter_mut().enumerate() {
                        *v = sampling::place(self.sampling, *v, m, n_base, first + c, design);
                    }
                    factor_rng = Some(f);
                } else {
                    u = [unit(&mut rng), unit(&mut rng)].map(|v| {
                        dim += 1;
                        sampling::place(self.sampling, v, r, n, dim - 1, design)
                    });
                }
                factor += 1;
            }
            let rng = factor_rng.as_mut().unwrap_or(&mut rng);
            match d.dist {
                Distribution::Choice(ref options) => {
                    let k = ((u[0] * options.len() as f64) as usize).min(options.len() - 1);
                    let v = fill(&options[k], &mut |lo, hi| lo + (hi - lo) * unit(rng));
                    out.push((d.key.clone(), v));
                }
                Distribution::Uniform { lo, hi } => {
                    out.push((d.key.clone(), toml::Value::Float(lo + (hi - lo) * u[0])));
                }
                Distribution::Relative { base, frac } => {
                    let v = base * (1.0 + frac * (2.0 * u[0] - 1.0));
                    out.push((d.key.clone(), toml::Value::Float(v)));
                }
                Distribution::Normal { mean, std } => {
                    let z = libm::sqrt(-2.0 * libm::log(1.0 - u[0]))
                        * libm::cos(2.0 * std::f64::consts::PI * u[1]);
                    out.push((d.key.clone(), toml::Value::Float(mean + std * z)));
                }
                Distribution::Horizontal { lo, hi } => {
                    let s = lo + (hi - lo) * u[0];
                    let a = 2.0 * std::f64::consts::PI * u[1];
                    out.push((d.key.child(0), toml::Value::Float(s * libm::cos(a))));
                    out.push((d.key.child(1), toml::Value::Float(s * libm::sin(a))));
                    out.push((d.key.child(2), toml::Value::Float(0.0)));
                }
            }
        }
        out
    }
}
