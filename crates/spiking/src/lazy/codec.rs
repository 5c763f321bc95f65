//! The engine's state in the network state format (see the crate
//! documentation, "lazy engine state").

use super::state::slot;
use super::{LANE, LINE, LazyEngine, RECORDS};
use crate::StateError;
use crate::engine::{Rule, SynapseEngine};
use crate::state::{Reader, Writer};

impl LazyEngine {
    /// Rebuilds an engine from [`SynapseEngine::encode`]'s bytes; `t` is
    /// the network's time (the next step).
    pub(crate) fn decode(
        r: &mut Reader,
        t: u64,
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        exists: Option<&[bool]>,
    ) -> Result<Self, StateError> {
        let bad = |what: &str| StateError::Malformed(format!("lazy engine: {what}"));
        let mut e = LazyEngine::new(n_pre, n_post, rule, 0.0, exists);
        let (npad, nb) = (e.npad, e.nb);
        let base = r.u64("lazy window base")?;
        let k = r.u32("lazy window position")?;
        let sign = r.u8("lazy segment sign")? as i8;
        let restart = r.u8("lazy restart flag")?;
        if k >= e.win.len {
            return Err(bad(&format!(
                "window position {k} is not below the window length {}",
                e.win.len
            )));
        }
        if !(-1..=1).contains(&sign) || restart > 1 {
            return Err(bad("segment sign or restart flag out of range"));
        }
        if base > t || (rule.plastic && t - base > e.win.len_ms) {
            return Err(bad(&format!("window base {base} does not fit time {t}")));
        }
        let ku = k as usize;
        let g = r.f64s("lazy prefix sums", ku + 1)?;
        if g.iter().any(|x| !x.is_finite()) || g[0] != 0.0 {
            return Err(bad("prefix sums are not finite"));
        }
        let hist = r.f64s("lazy column levels", (ku + 1) * npad)?;
        let row_m = r.u32s("lazy row marks", n_pre)?;
        let row_r = r.f64s("lazy row trace factors", n_pre)?;
        let col_a = r.f64s("lazy column sums", npad)?;
        let col_b = r.f64s("lazy column sums", npad)?;
        let rec_k = r.u32s("lazy column periods", RECORDS * npad)?;
        let rec_c = r.f64s("lazy column jumps", RECORDS * npad)?;
        let syn = r.f64s("lazy synapses", n_pre * nb * LINE)?;
        if row_m.iter().chain(&rec_k).any(|&m| m > k)
            || (npad..RECORDS * npad).any(|x| rec_k[x] > rec_k[x - npad])
        {
            return Err(bad("synchronisation mark past the present"));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&hist) && finite(&row_r) && finite(&col_b) && finite(&syn)) {
            return Err(bad("non-finite value"));
        }
        if row_r.iter().any(|&x| x < 0.0)
            || rec_c.iter().any(|&x| !(x >= 0.0 && x.is_finite()))
            || (0..npad).any(|j| !(col_a[j] >= rec_c[j] && col_a[j].is_finite()))
        {
            return Err(bad("negative trace factor or inconsistent column sums"));
        }
        e.win.base = base;
        e.win.k = k;
        e.win.sign = sign;
        e.win.restart = restart == 1;
        e.win.g[..=ku].copy_from_slice(&g);
        e.win.hist[..(ku + 1) * npad].copy_from_slice(&hist);
        for i in 0..n_pre {
            e.row_m[i] = row_m[i];
            e.row_g[i] = g[row_m[i] as usize];
        }
        e.row_r = row_r;
        for (x, &kk) in rec_k.iter().enumerate() {
            e.rec_g[x] = g[kk as usize];
        }
        e.rec_k = rec_k;
        e.rec_c.copy_from_slice(&rec_c);
        e.col_a.copy_from_slice(&col_a);
        e.col_b.copy_from_slice(&col_b);
        e.syn.copy_from_slice(&syn);
        for i in 0..n_pre {
            for j in n_post..npad {
                let s = slot(nb, i, j);
                if (0..4).any(|q| e.syn[s + q * LANE] != 0.0) {
                    return Err(bad("padding is not zero"));
                }
            }
        }
        let (w, el) = (e.weights(), e.eligibility());
        crate::engine::check_weights(&w, &el, &rule, exists)?;
        Ok(e)
    }

    /// Writes the engine's state ([`SynapseEngine::encode`]).
    pub(super) fn encode_state(&self, w: &mut Writer) {
        let k = self.win.k as usize;
        w.u64(self.win.base);
        w.u32(self.win.k);
        w.u8(self.win.sign as u8);
        w.u8(self.win.restart as u8);
        w.f64s(&self.win.g[..=k]);
        w.f64s(&self.win.hist[..(k + 1) * self.npad]);
        for &m in &self.row_m {
            w.u32(m);
        }
        w.f64s(&self.row_r);
        w.f64s(&self.col_a);
        w.f64s(&self.col_b);
        for &m in &self.rec_k {
            w.u32(m);
        }
        w.f64s(&self.rec_c);
        w.f64s(&self.syn);
    }
}
