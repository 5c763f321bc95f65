//! A borrowed view of everything of an engine but its lines, and the
//! loops over lines and rows that run the kernels.

use super::kernels::{Deep, Lanes, ONE8, RowSc, lane8, part_mut, sync_line, touch_line};
use super::state::Window;
use super::{LANE, LINE};
use crate::engine::Rule;

/// The column vectors a row touch reads.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cols<'a> {
    pub(super) a: &'a [f64],
    pub(super) b: &'a [f64],
    /// The spike-period records (`RECORDS × npad`).
    pub(super) rec_c: &'a [f64],
    pub(super) rec_g: &'a [f64],
    pub(super) dg0: &'a [f64],
    pub(super) lv: &'a [f64],
    pub(super) npad: usize,
}

/// The column values of one line.
#[derive(Debug, Clone, Copy)]
pub(super) struct ColLine<'a> {
    pub(super) a: &'a [f64; LANE],
    pub(super) b: &'a [f64; LANE],
    pub(super) c0: &'a [f64; LANE],
    pub(super) dg0: &'a [f64; LANE],
    pub(super) lv: &'a [f64; LANE],
    /// The records, for the older periods: `rec_*[r × npad + c..]`.
    pub(super) rec_c: &'a [f64],
    pub(super) rec_g: &'a [f64],
    pub(super) npad: usize,
    pub(super) c: usize,
}

impl<'a> Cols<'a> {
    #[inline(always)]
    fn line(&self, c: usize) -> ColLine<'a> {
        ColLine {
            a: lane8(self.a, c),
            b: lane8(self.b, c),
            c0: lane8(self.rec_c, c),
            dg0: lane8(self.dg0, c),
            lv: lane8(self.lv, c),
            rec_c: self.rec_c,
            rec_g: self.rec_g,
            npad: self.npad,
            c,
        }
    }

    /// The lines, in order.
    #[inline(always)]
    fn lines(&self, nb: usize) -> impl Iterator<Item = ColLine<'a>> {
        let n = nb * LANE;
        let (a, _) = self.a[..n].as_chunks::<LANE>();
        let (b, _) = self.b[..n].as_chunks::<LANE>();
        let (c0, _) = self.rec_c[..n].as_chunks::<LANE>();
        let (dg0, _) = self.dg0[..n].as_chunks::<LANE>();
        let (lv, _) = self.lv[..n].as_chunks::<LANE>();
        let (rec_c, rec_g, npad) = (self.rec_c, self.rec_g, self.npad);
        a.iter().zip(b).zip(c0).zip(dg0).zip(lv).enumerate().map(
            move |(i, ((((a, b), c0), dg0), lv))| ColLine {
                a,
                b,
                c0,
                dg0,
                lv,
                rec_c,
                rec_g,
                npad,
                c: i * LANE,
            },
        )
    }
}

/// Everything of an engine but its lines, borrowed (so that the lines can
/// be rewritten while the rest is read).
#[derive(Debug, Clone, Copy)]
pub(super) struct View<'a> {
    pub(super) rule: &'a Rule,
    pub(super) win: &'a Window,
    pub(super) row_m: &'a [u32],
    pub(super) row_g: &'a [f64],
    pub(super) row_r: &'a [f64],
    pub(super) cols: Cols<'a>,
    pub(super) present: Option<&'a [f64]>,
    pub(super) tail: &'a [f64; LANE],
    pub(super) n_pre: usize,
    pub(super) n_post: usize,
    pub(super) nb: usize,
    pub(super) npad: usize,
}

impl View<'_> {
    #[inline(always)]
    fn row_sc(&self, i: usize) -> RowSc<'_> {
        let gn = self.win.g[self.win.k as usize];
        RowSc {
            ar: self.rule.a_plus * self.row_r[i],
            gn,
            dgm: gn - self.row_g[i],
            w_min: self.rule.w_min,
            w_max: self.rule.w_max,
            still: self.win.still(),
            deep: Deep {
                hist: &self.win.hist,
                g: &self.win.g,
                npad: self.npad,
                m: self.row_m[i] as usize,
                n: self.win.k as usize,
            },
        }
    }

    /// The lines of the all-to-all rows that need no mask.
    #[inline(always)]
    fn full_lines(&self) -> usize {
        if self.n_post.is_multiple_of(LANE) {
            self.nb
        } else {
            self.nb - 1
        }
    }

    /// Row touch of row i (a pre spike): fold, LTD, delivery into `syn`.
    #[inline(always)]
    pub(super) fn touch<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        lines: &mut [f64],
        i: usize,
        syn: &mut [f64],
    ) {
        let sc = self.row_sc(i);
        let gain = self.rule.gain;
        let row = &mut lines[i * self.nb * LINE..(i + 1) * self.nb * LINE];
        let syn = &mut syn[..self.nb * LANE];
        let full = match self.present {
            Some(_) => 0,
            None => self.full_lines(),
        };
        let (lns, _) = row.as_chunks_mut::<LINE>();
        let (sys, _) = syn.as_chunks_mut::<LANE>();
        for (b, ((ln, sy), col)) in lns
            .iter_mut()
            .zip(sys.iter_mut())
            .zip(self.cols.lines(self.nb))
            .enumerate()
        {
            if b < full {
                touch_line::<V, INC_POS, APOS, false>(ln, &ONE8, &col, &sc, gain, sy);
            } else {
                let pr = match self.present {
                    Some(p) => lane8(p, i * self.npad + col.c),
                    None => self.tail,
                };
                touch_line::<V, INC_POS, APOS, true>(ln, pr, &col, &sc, gain, sy);
            }
        }
    }

    /// Line (i, b) brought to the present: `(w, e)`. Needs the `dg0`
    /// scratch filled.
    #[inline(always)]
    fn synced_line<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        ln: &[f64; LINE],
        i: usize,
        b: usize,
        sc: &RowSc,
    ) -> (V, V) {
        let pwk = self.win.pw[self.win.k as usize];
        let c = b * LANE;
        let col = self.cols.line(c);
        match self.present {
            Some(p) => {
                let pr = lane8(p, i * self.npad + c);
                sync_line::<V, INC_POS, APOS, true>(ln, pr, &col, sc, pwk)
            }
            None if b >= self.full_lines() => {
                sync_line::<V, INC_POS, APOS, true>(ln, self.tail, &col, sc, pwk)
            }
            None => sync_line::<V, INC_POS, APOS, false>(ln, &ONE8, &col, sc, pwk),
        }
    }

    /// Every line brought to the present (`f(i, b, w, e)`), without
    /// storing. Needs the `dg0` scratch filled.
    #[inline(always)]
    pub(super) fn each_synced<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        lines: &[f64],
        mut f: impl FnMut(usize, usize, &[f64; LANE], &[f64; LANE]),
    ) {
        for i in 0..self.n_pre {
            let sc = self.row_sc(i);
            for b in 0..self.nb {
                let off = (i * self.nb + b) * LINE;
                let ln: &[f64; LINE] = lines[off..off + LINE].try_into().expect("line");
                let (w, e) = self.synced_line::<V, INC_POS, APOS>(ln, i, b, &sc);
                let (mut wa, mut ea) = ([0.0; LANE], [0.0; LANE]);
                w.store(&mut wa);
                e.store(&mut ea);
                f(i, b, &wa, &ea);
            }
        }
    }

    /// Every line brought to the present and stored for a new window:
    /// `w`, `E = e`, `σA = σB = 0`. Needs the `dg0` scratch filled.
    #[inline(always)]
    pub(super) fn sync_store<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        lines: &mut [f64],
    ) {
        for i in 0..self.n_pre {
            let sc = self.row_sc(i);
            for b in 0..self.nb {
                let off = (i * self.nb + b) * LINE;
                let ln: &mut [f64; LINE] = (&mut lines[off..off + LINE]).try_into().expect("line");
                let (w, e) = self.synced_line::<V, INC_POS, APOS>(ln, i, b, &sc);
                w.store(part_mut(ln, 0));
                e.store(part_mut(ln, 1));
                ln[2 * LANE..].fill(0.0);
            }
        }
    }
}
