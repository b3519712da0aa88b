//! The layout of the flat continuous state `x` of a [`super::Human`], used by the derivative
//! and by the state names, so that the two cannot disagree.
//!
//! `x = [q (nv); q̇ (nv); limb block × 4 (in [`Limb`] order); seat filter (12)]`.
//!
//! One limb block ([`LimbBlock::LEN`] = 137 entries):
//!
//! | entries | what | unit, frame |
//! | --- | --- | --- |
//! | 0..3 | PT1 state of the limb base position | m, seat frame |
//! | 3..7 | PT1 state of the limb base orientation, quaternion `[x, y, z, w]` | seat frame |
//! | 7..13 | PT1 state of the limb base twist `[ω; v]` | rad/s, m/s, limb base axes |
//! | 13..19 | PT1 state of the limb base acceleration, gravity folded in | limb base axes |
//! | 19..25 | PT1 state of the wrench at the tip `[m; f]` | N·m, N, limb base axes |
//! | 25..74 | K_a, row-major 7×7 | N·m/rad |
//! | 74..123 | D_a, row-major 7×7 | N·m·s/rad |
//! | 123..130 | reference filter r | rad |
//! | 130..137 | reference filter ṙ | rad/s |
//!
//! The seat filter: PT1 states of the seat twist (6) and acceleration (6), seat axes, for the
//! torso and neck posture control.

use crate::anthropometry::Limb;
use std::ops::Range;

/// Where one limb's entries sit in `x`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct LimbBlock {
    /// Offset of the block in `x`.
    pub off: usize,
}

impl LimbBlock {
    /// Entries of the block.
    pub const LEN: usize = 137;
    /// PT1-filtered inputs at the start of the block: position 3, quaternion 4, twist 6,
    /// acceleration 6, tip wrench 6.
    pub const FILTERED: usize = 25;
    const QUAT: usize = 3;
    const K_A: usize = 25;
    const D_A: usize = 74;
    const R: usize = 123;
    const RD: usize = 130;

    /// The PT1-filtered inputs (see [`Self::FILTERED`]).
    pub fn filtered(self) -> Range<usize> {
        self.off..self.off + Self::FILTERED
    }
    /// The base orientation filter's quaternion (4 entries).
    pub fn quat(self) -> usize {
        self.off + Self::QUAT
    }
    /// K_a (49 entries, row-major).
    pub fn k_a(self) -> usize {
        self.off + Self::K_A
    }
    /// D_a (49 entries, row-major).
    pub fn d_a(self) -> usize {
        self.off + Self::D_A
    }
    /// Reference filter r (7 entries).
    pub fn r(self) -> usize {
        self.off + Self::R
    }
    /// Reference filter ṙ (7 entries).
    pub fn rd(self) -> usize {
        self.off + Self::RD
    }
    /// What entry `rel` of a block holds.
    fn part(rel: usize) -> &'static str {
        match rel {
            0..=2 => "base position filter",
            3..=6 => "base orientation filter",
            7..=12 => "base twist filter",
            13..=18 => "base acceleration filter",
            19..=24 => "tip wrench filter",
            25..=73 => "K_a",
            74..=122 => "D_a",
            123..=129 => "reference filter r",
            _ => "reference filter rate",
        }
    }
}

/// The whole state's layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct StateLayout {
    /// Number of DOFs.
    pub nv: usize,
    /// The four limb blocks, in [`Limb`] order.
    pub limbs: [LimbBlock; 4],
    /// Offset of the seat filter (12 entries: twist, then acceleration).
    pub seat: usize,
    /// Length of `x`.
    pub len: usize,
}

impl StateLayout {
    /// Entries of the seat filter.
    pub const SEAT_LEN: usize = 12;

    pub fn new(nv: usize) -> Self {
        let limbs = std::array::from_fn(|k| LimbBlock { off: 2 * nv + k * LimbBlock::LEN });
        let seat = 2 * nv + 4 * LimbBlock::LEN;
        Self { nv, limbs, seat, len: seat + Self::SEAT_LEN }
    }
    /// The joint angles q.
    pub fn q(&self) -> Range<usize> {
        0..self.nv
    }
    /// The joint rates q̇.
    pub fn v(&self) -> Range<usize> {
        self.nv..2 * self.nv
    }
    /// The name of entry `i`, with `dof(d)` the name of DOF d.
    pub fn name(&self, i: usize, dof: impl Fn(usize) -> String) -> String {
        let nv = self.nv;
        if i < nv {
            format!("q[{}]", dof(i))
        } else if i < 2 * nv {
            format!("v[{}]", dof(i - nv))
        } else if i >= self.seat {
            format!("seat filter[{}]", i - self.seat)
        } else {
            let k = (i - 2 * nv) / LimbBlock::LEN;
            format!("{:?} {}", Limb::ALL[k], LimbBlock::part((i - 2 * nv) % LimbBlock::LEN))
        }
    }
}
