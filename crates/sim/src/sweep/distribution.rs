//! The distributions a sweep's dispersions draw from, and the `{ uniform = [lo, hi] }`
//! templates a `choice` option may hold.

/// A dispersion's distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform in [lo, hi).
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Normal (Box–Muller).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// `base`·(1 + `frac`·(2u − 1)), u uniform in [0, 1): within ±`frac` of `base`.
    Relative {
        /// The base scenario's value.
        base: f64,
        /// Largest relative change (< 1).
        frac: f64,
    },
    /// A horizontal 3-vector: speed uniform in [lo, hi), direction uniform in [0, 2π).
    Horizontal {
        /// Slowest.
        lo: f64,
        /// Fastest.
        hi: f64,
    },
    /// One of the options, uniformly; `{ uniform = [lo, hi] }` inside an option is drawn.
    Choice(Vec<toml::Value>),
}

/// Most options a `choice` may list.
pub const MAX_CHOICES: usize = 1000;

/// `[lo, hi]` when `v` is a template number `{ uniform = [lo, hi] }`.
fn template(v: &toml::Value) -> Option<(f64, f64)> {
    let t = v.as_table()?;
    let [lo, hi] = t.get("uniform")?.as_array()?.as_slice() else {
        return None;
    };
    let f = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
    (t.len() == 1).then_some((f(lo)?, f(hi)?))
}

/// `v` with every template number replaced by `pick(lo, hi)`, in document order.
pub(super) fn fill(v: &toml::Value, pick: &mut impl FnMut(f64, f64) -> f64) -> toml::Value {
    if let Some((lo, hi)) = template(v) {
        return toml::Value::Float(pick(lo, hi));
    }
    match v {
        toml::Value::Table(t) => {
            toml::Value::Table(t.iter().map(|(k, x)| (k.clone(), fill(x, pick))).collect())
        }
        toml::Value::Array(a) => toml::Value::Array(a.iter().map(|x| fill(x, pick)).collect()),
        other => other.clone(),
    }
}

/// Check every template number of `v` (finite, lo < hi); the first bad one's message.
pub(super) fn check_templates(v: &toml::Value) -> std::result::Result<(), String> {
    let mut bad = None;
    fill(v, &mut |lo, hi| {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) && bad.is_none() {
            bad = Some(format!("uniform = [{lo}, {hi}] needs finite lo < hi"));
        }
        lo
    });
    bad.map_or(Ok(()), Err)
}
