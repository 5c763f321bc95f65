//! The engine's steps: the column work and row touches of a step, the
//! weight update, window restarts and copies brought to the present, each
//! compiled per instruction set.

#[cfg(test)]
use super::count;
use super::kernels::{Lanes, deliver_row, dg0_values};
use super::view::{Cols, View};
use super::{LANE, LEVEL_LIMIT, LazyEngine, RECORDS};
use crate::engine::{Side, SynapseEngine, flush};
use crate::simd::{AVec, per_isa};
use crate::state::Writer;

impl LazyEngine {
    fn fill_dg0(&mut self) {
        dg0_values(
            self.win.g[self.win.k as usize],
            &self.rec_g[..self.npad],
            &mut self.dg0,
        );
    }

    /// Everything but the lines, borrowed.
    fn view(&self) -> View<'_> {
        self.view_with(&self.dg0)
    }

    /// [`Self::view`] with another `dg0` scratch.
    fn view_with<'a>(&'a self, dg0: &'a [f64]) -> View<'a> {
        View {
            rule: &self.rule,
            win: &self.win,
            row_m: &self.row_m,
            row_g: &self.row_g,
            row_r: &self.row_r,
            cols: Cols {
                a: &self.col_a,
                b: &self.col_b,
                rec_c: &self.rec_c,
                rec_g: &self.rec_g,
                dg0,
                lv: &self.lv,
                npad: self.npad,
            },
            present: self.present.as_deref(),
            tail: &self.tail,
            n_pre: self.n_pre,
            n_post: self.n_post,
            nb: self.nb,
            npad: self.npad,
        }
    }

    /// Weights (`w`) or eligibilities brought to the present, row-major.
    // Inlined into the `target_feature` entry points, as `restart_inner`:
    // otherwise the SIMD intrinsics stay out-of-line calls.
    #[inline(always)]
    fn synced_copy<V: Lanes>(&self, want_w: bool) -> Vec<f64> {
        // Its own `dg0` scratch, so that nothing of `self` changes (and
        // nothing is cloned).
        let mut dg0 = AVec::zeros(self.npad);
        dg0_values(
            self.win.g[self.win.k as usize],
            &self.rec_g[..self.npad],
            &mut dg0,
        );
        let mut out = vec![0.0; self.n_pre * self.n_post];
        let n_post = self.n_post;
        let v = self.view_with(&dg0);
        let mut put = |i: usize, b: usize, w: &[f64; LANE], el: &[f64; LANE]| {
            let lanes = LANE.min(n_post - b * LANE);
            let src = if want_w { w } else { el };
            out[i * n_post + b * LANE..][..lanes].copy_from_slice(&src[..lanes]);
        };
        match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
            (true, true) => v.each_synced::<V, true, true>(&self.syn, &mut put),
            (true, false) => v.each_synced::<V, true, false>(&self.syn, &mut put),
            (false, true) => v.each_synced::<V, false, true>(&self.syn, &mut put),
            (false, false) => v.each_synced::<V, false, false>(&self.syn, &mut put),
        }
        out
    }

    /// Brings every synapse to the present and starts a new window at
    /// step `base` (see the module documentation).
    #[inline(always)]
    fn restart_inner<V: Lanes>(&mut self, base: u64) {
        #[cfg(test)]
        count(2);
        if self.rule.plastic {
            self.fill_dg0();
            let mut syn = std::mem::take(&mut self.syn);
            let v = self.view();
            match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
                (true, true) => v.sync_store::<V, true, true>(&mut syn),
                (true, false) => v.sync_store::<V, true, false>(&mut syn),
                (false, true) => v.sync_store::<V, false, true>(&mut syn),
                (false, false) => v.sync_store::<V, false, false>(&mut syn),
            }
            self.syn = syn;
        }
        let f = self.win.tpow[(base - self.win.base) as usize];
        for r in &mut self.row_r {
            *r = flush(*r * f);
        }
        self.row_m.fill(0);
        self.row_g.fill(0.0);
        self.col_a.fill(0.0);
        self.col_b.fill(0.0);
        self.rec_k.fill(0);
        self.rec_g.fill(0.0);
        self.rec_c.fill(0.0);
        self.win.hist[..self.npad].fill(0.0);
        self.win.k = 0;
        self.win.g[0] = 0.0;
        self.win.base = base;
        self.win.sign = 0;
        self.win.restart = false;
    }

    /// The step's column work, then its row touches (see
    /// [`SynapseEngine::pair_and_transmit`]).
    #[inline(always)]
    fn pass_inner<V: Lanes>(
        &mut self,
        t: u64,
        Side {
            fired: pre,
            trace: x_pre,
        }: Side<'_>,
        Side {
            fired: post,
            trace: x_post,
        }: Side<'_>,
        syn: &mut [f64],
    ) {
        let plastic = self.rule.plastic;
        if !plastic {
            for &i in pre {
                deliver_row(&self.syn, i as usize, self.nb, self.rule.gain, syn);
            }
            return;
        }
        if self.win.restart || t - self.win.base >= self.win.len_ms {
            self.restart_inner::<V>(t);
        }
        let rel = (t - self.win.base) as usize;
        let k = self.win.k as usize;
        let gk = self.win.g[k];
        if !post.is_empty() {
            let c = self.win.tpow[rel] * self.win.pinv[k];
            let cg = c * gk;
            let npad = self.npad;
            for &j in post {
                let j = j as usize;
                if self.rec_k[j] != k as u32 {
                    for r in (1..RECORDS).rev() {
                        let (to, from) = (r * npad + j, (r - 1) * npad + j);
                        self.rec_k[to] = self.rec_k[from];
                        self.rec_g[to] = self.rec_g[from];
                        self.rec_c[to] = self.rec_c[from];
                    }
                    self.rec_k[j] = k as u32;
                    self.rec_g[j] = gk;
                    self.rec_c[j] = 0.0;
                }
                self.col_a[j] += c;
                self.col_b[j] += cg;
                self.rec_c[j] += c;
                if self.col_a[j] > LEVEL_LIMIT {
                    self.win.restart = true;
                }
            }
        }
        if pre.is_empty() {
            return;
        }
        let lvs = self.rule.a_minus * self.win.pinv[k];
        let n = self.npad;
        for (lv, &x) in self.lv[..n].iter_mut().zip(&x_post[..n]) {
            *lv = lvs * x;
        }
        // The folds of a window of zero increments read no `dg0`.
        if !self.win.still() {
            self.fill_dg0();
        }
        let syn = &mut syn[..self.npad];
        let mut lines = std::mem::take(&mut self.syn);
        {
            let v = self.view();
            for &i in pre {
                let i = i as usize;
                match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
                    (true, true) => v.touch::<V, true, true>(&mut lines, i, syn),
                    (true, false) => v.touch::<V, true, false>(&mut lines, i, syn),
                    (false, true) => v.touch::<V, false, true>(&mut lines, i, syn),
                    (false, false) => v.touch::<V, false, false>(&mut lines, i, syn),
                }
            }
        }
        self.syn = lines;
        let inv = self.win.tinv[rel];
        for &i in pre {
            let i = i as usize;
            let x = if self.rule.trace_add {
                x_pre[i] + 1.0
            } else {
                1.0
            };
            self.row_r[i] = x * inv;
            self.row_m[i] = k as u32;
            self.row_g[i] = gk;
        }
    }
}

/// [`per_isa!`] with the lazy kernels' instruction sets (fused
/// multiply-adds in every form).
macro_rules! lazy_isa {
    ($($item:tt)*) => {
        per_isa! { avx512 ["avx512f", "avx2", "fma"] avx2 ["avx2", "fma"] $($item)* }
    };
}

lazy_isa! {
    /// [`LazyEngine::restart_inner`] on the best instruction set allowed.
    fn restart(e: &mut LazyEngine, base: u64) where at most e.isa;
    |V| { e.restart_inner::<V>(base) }
}

lazy_isa! {
    /// [`LazyEngine::synced_copy`] on the best instruction set allowed.
    fn copy(e: &LazyEngine, want_w: bool) -> Vec<f64> where at most e.isa;
    |V| { e.synced_copy::<V>(want_w) }
}

lazy_isa! {
    /// [`LazyEngine::pass_inner`] on the best instruction set allowed.
    fn pass(e: &mut LazyEngine, t: u64, pre: Side<'_>, post: Side<'_>, syn: &mut [f64])
    where at most e.isa;
    |V| { e.pass_inner::<V>(t, pre, post, syn) }
}

impl SynapseEngine for LazyEngine {
    fn pair_and_transmit(&mut self, t: u64, pre: Side<'_>, post: Side<'_>, syn: &mut [f64]) {
        if pre.fired.is_empty() && (post.fired.is_empty() || !self.rule.plastic) {
            // Still restart a window that has run out of steps, so that
            // `t − base` stays inside the tables.
            if self.rule.plastic && (self.win.restart || t - self.win.base >= self.win.len_ms) {
                restart(self, t);
            }
            return;
        }
        pass(self, t, pre, post, syn);
    }

    fn update(&mut self, t: u64, inc: Option<f64>) {
        if !self.rule.plastic {
            return;
        }
        let inc = inc.unwrap_or(0.0);
        let sign: i8 = if inc > 0.0 {
            1
        } else if inc < 0.0 {
            -1
        } else {
            0
        };
        // A window holds increments of one sign, or only zeros (so that
        // folds over zero increments return the weights bit for bit).
        if self.win.sign != 0 && sign != self.win.sign {
            restart(self, t + 1);
        }
        if sign != 0 {
            self.win.sign = sign;
        }
        let k = self.win.k as usize;
        self.win.g[k + 1] = self.win.g[k] + inc * self.win.pw[k];
        self.win.k += 1;
        let npad = self.npad;
        self.win.hist[(k + 1) * npad..(k + 2) * npad].copy_from_slice(&self.col_a);
        if self.win.k == self.win.len {
            restart(self, t + 1);
        }
    }

    fn freeze(&mut self, t: u64) {
        if self.rule.plastic && self.win.sign != 0 {
            restart(self, t);
        }
    }

    fn weights(&self) -> Vec<f64> {
        copy(self, true)
    }

    fn eligibility(&self) -> Vec<f64> {
        copy(self, false)
    }

    fn encode(&self, w: &mut Writer) {
        self.encode_state(w);
    }
}
