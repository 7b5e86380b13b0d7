//! The nonlinear blocks of a [`Dircon`], one builder per kind, in the
//! order the rows are numbered: for each mode its knots' dynamics and
//! contact blocks, its intervals' collocation blocks and the impact into
//! it; then the frame bounds.

use super::blocks::{Block, BlockKind, YDims};
use super::error::TranscriptionError as E;
use super::layout::{ForceSlot, KnotVars};
use super::problem::Dircon;
use super::spec::{Anchor, Mode};

/// Indices `start..start + n`.
fn range(start: usize, n: usize) -> Vec<usize> {
    (start..start + n).collect()
}

/// A knot's `q`, `v` and `a`, in that order: how every block that reads a
/// knot's state begins its variables.
fn state_vars(kv: &KnotVars, nv: usize) -> Vec<usize> {
    let mut vars = range(kv.q, nv);
    vars.extend(range(kv.v, nv));
    vars.extend(range(kv.a, nv));
    vars
}

/// What a mode's contacts give its blocks: the force components and the
/// contact rows with their anchors.
struct ModeContacts {
    /// `(point, axis)` of each force component.
    forces: Vec<(usize, usize)>,
    /// Each anchor variable once (a variable listed twice in a block
    /// would count its Hessian pairs wrongly).
    anchor_vars: Vec<usize>,
    /// Each position row's offset, moved into its bounds: `p - x = offset`.
    offsets: Vec<f64>,
    /// `(point, axis, anchor)` of each row: see [`Block::contact_rows`].
    rows: Vec<(usize, usize, Result<f64, usize>)>,
    /// Each component's name, `frame.axis`.
    names: Vec<String>,
}

impl ModeContacts {
    fn new(dircon: &Dircon, m: usize) -> Result<Self, E> {
        let (l, mode) = (&dircon.layout, &dircon.spec.modes[m]);
        let slots = &l.slots[m][..];
        let mut this = Self {
            forces: slots
                .iter()
                .map(|s| (s.point_slot, s.axis.index()))
                .collect(),
            anchor_vars: Vec::new(),
            offsets: Vec::new(),
            rows: Vec::new(),
            names: slots.iter().map(|s| slot_name(mode, s)).collect(),
        };
        for s in slots {
            let anchor = &mode.contacts[s.contact].points[s.point]
                .axes
                .iter()
                .find(|a| a.axis == s.axis)
                .expect("slot built from this axis")
                .anchor;
            let a = match anchor {
                Anchor::Fixed(v) => {
                    this.offsets.push(0.0);
                    Ok(*v)
                }
                Anchor::Variable { name, offset } => {
                    let idx = l
                        .extra(name)
                        .ok_or_else(|| E::UnknownVariable(name.clone()))?;
                    this.offsets.push(*offset);
                    let k = this
                        .anchor_vars
                        .iter()
                        .position(|&i| i == idx)
                        .unwrap_or_else(|| {
                            this.anchor_vars.push(idx);
                            this.anchor_vars.len() - 1
                        });
                    Err(k)
                }
            };
            this.rows.push((s.point_slot, s.axis.index(), a));
        }
        Ok(this)
    }

    fn nf(&self) -> usize {
        self.forces.len()
    }
}

fn slot_name(mode: &Mode, s: &ForceSlot) -> String {
    let c = &mode.contacts[s.contact];
    format!("{}.{}", c.points[s.point].frame, s.axis.name())
}

impl Dircon {
    /// Builds every nonlinear block, in row order (see the module).
    pub(super) fn build_blocks(
        &mut self,
        actuated: &[usize],
        bound_points: &[usize],
    ) -> Result<(), E> {
        let mut blocks = Vec::new();
        for m in 0..self.spec.modes.len() {
            let contacts = ModeContacts::new(self, m)?;
            for (k, kv) in self.layout.knots[m].iter().enumerate() {
                let tag = format!("[mode {m}][knot {k}]");
                blocks.push(self.dynamics_block(&tag, kv, &contacts, actuated));
                if contacts.nf() > 0 {
                    blocks.push(self.contact_block(&tag, kv, &contacts));
                }
            }
            for i in 0..self.layout.intervals[m].len() {
                blocks.push(self.collocation_block(m, i, &contacts, actuated));
            }
            if m > 0 {
                blocks.push(self.impact_block(m, &contacts));
            }
        }
        blocks.extend(self.frame_bound_blocks(bound_points)?);
        self.blocks = blocks;
        Ok(())
    }

    /// Bounds on one frame coordinate at the knots the spec lists (the
    /// frames' points in `bound_points`): z = q.
    fn frame_bound_blocks(&self, bound_points: &[usize]) -> Result<Vec<Block>, E> {
        let mut out = Vec::new();
        for (fb, &point) in self.spec.frame_bounds.iter().zip(bound_points) {
            let ks = self
                .layout
                .knots
                .get(fb.mode)
                .ok_or_else(|| E::NoSuchKnot {
                    what: fb.name.clone(),
                    mode: fb.mode,
                    knot: 0,
                })?;
            for &k in &fb.knots {
                let kv = ks.get(k).ok_or_else(|| E::NoSuchKnot {
                    what: fb.name.clone(),
                    mode: fb.mode,
                    knot: k,
                })?;
                let name = format!("{}[mode {}][knot {k}]", fb.name, fb.mode);
                let kind = BlockKind::FrameBound {
                    point,
                    axis: fb.axis.index(),
                };
                let dims = YDims::new(self.layout.nv, 0, 0, 0, 0);
                out.push(Block {
                    lower: vec![fb.lower],
                    upper: vec![fb.upper],
                    ..Block::equality(kind, name.clone(), vec![name], range(kv.q, dims.nv), dims)
                });
            }
        }
        Ok(out)
    }

    /// `family{tag}.{velocity coordinate}` for each velocity coordinate.
    fn velocity_row_names(&self, family: &str, tag: &str) -> Vec<String> {
        self.model
            .velocity_names()
            .iter()
            .map(|n| format!("{family}{tag}.{n}"))
            .collect()
    }

    /// `M a + h - J^T lambda - B u = 0` at a knot: z = [q, v, a, lambda, u].
    fn dynamics_block(
        &self,
        tag: &str,
        kv: &KnotVars,
        contacts: &ModeContacts,
        actuated: &[usize],
    ) -> Block {
        let (nv, nu, nf) = (self.layout.nv, self.layout.nu, contacts.nf());
        let mut vars = state_vars(kv, nv);
        vars.extend(range(kv.lambda, nf));
        vars.extend(range(kv.u, nu));
        Block {
            forces: contacts.forces.clone(),
            actuated: actuated.to_vec(),
            ..Block::equality(
                BlockKind::Dynamics,
                format!("dynamics{tag}"),
                self.velocity_row_names("dynamics", tag),
                vars,
                YDims::new(nv, nf, 0, nu, 0),
            )
        }
    }

    /// The contact points' positions (against their anchors), velocities
    /// and accelerations at a knot: z = [q, v, a, anchors].
    fn contact_block(&self, tag: &str, kv: &KnotVars, contacts: &ModeContacts) -> Block {
        let (nv, nf) = (self.layout.nv, contacts.nf());
        let mut vars = state_vars(kv, nv);
        vars.extend(contacts.anchor_vars.iter().copied());
        let row_names = ["position", "velocity", "acceleration"]
            .iter()
            .flat_map(|what| {
                contacts
                    .names
                    .iter()
                    .map(move |slot| format!("contact_{what}{tag}.{slot}"))
            })
            .collect();
        let mut target = vec![0.0; 3 * nf];
        target[..nf].copy_from_slice(&contacts.offsets);
        Block {
            lower: target.clone(),
            upper: target,
            contact_rows: contacts.rows.clone(),
            ..Block::equality(
                BlockKind::Contact,
                format!("contact{tag}"),
                row_names,
                vars,
                YDims::new(nv, 0, 0, 0, contacts.anchor_vars.len()),
            )
        }
    }

    /// The Hermite-Simpson defects of interval `i` of mode `m`: z = [q_k,
    /// v_k, a_k, q_k1, v_k1, a_k1, u_k, u_k1, lambda_bar, gamma, h].
    fn collocation_block(
        &self,
        m: usize,
        i: usize,
        contacts: &ModeContacts,
        actuated: &[usize],
    ) -> Block {
        let l = &self.layout;
        let (nv, nu, nf) = (l.nv, l.nu, contacts.nf());
        let (k0, k1) = (&l.knots[m][i], &l.knots[m][i + 1]);
        let iv = &l.intervals[m][i];
        let tag = format!("[mode {m}][interval {i}]");
        let mut vars = state_vars(k0, nv);
        vars.extend(state_vars(k1, nv));
        vars.extend(range(k0.u, nu));
        vars.extend(range(k1.u, nu));
        vars.extend(range(iv.lambda_bar, nf));
        vars.extend(range(iv.gamma, nf));
        vars.push(l.h[m]);
        let mut row_names = self.velocity_row_names("collocation", &format!("{tag}.position"));
        row_names.extend(self.velocity_row_names("collocation", &format!("{tag}.dynamics")));
        Block {
            forces: contacts.forces.clone(),
            actuated: actuated.to_vec(),
            h_ref: l.h_ref[m],
            ..Block::equality(
                BlockKind::Collocation,
                format!("collocation{tag}"),
                row_names,
                vars,
                YDims::new(nv, nf, nf, nu, nv),
            )
        }
    }

    /// `M (v+ - v-) - J^T Lambda = 0` at the transition into mode `m`,
    /// with mode `m`'s contacts: z = [q, v-, v+, Lambda].
    fn impact_block(&self, m: usize, contacts: &ModeContacts) -> Block {
        let l = &self.layout;
        let (nv, nf) = (l.nv, contacts.nf());
        let pre = l.knots[m - 1].last().expect("modes have knots");
        let post = &l.knots[m][0];
        let mut vars = range(pre.q, nv);
        vars.extend(range(pre.v, nv));
        vars.extend(range(post.v, nv));
        vars.extend(range(l.impulse[m - 1], nf));
        let tag = format!("[transition {}]", m - 1);
        Block {
            forces: contacts.forces.clone(),
            ..Block::equality(
                BlockKind::Impact,
                format!("impact{tag}"),
                self.velocity_row_names("impact", &tag),
                vars,
                YDims::new(nv, nf, 0, 0, 0),
            )
        }
    }
}
