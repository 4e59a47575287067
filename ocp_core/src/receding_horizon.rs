//! A receding horizon: the node sequence of a [`ShootingProblem`] moved from one solve to the
//! next in place, as a model predictive controller does every cycle.
//!
//! Each cycle the caller describes the new horizon as a sequence of node kinds (`K`, e.g. "force
//! node 3", "step node before node 5"). [`RecedingHorizon::align`] matches it with the previous
//! one (a node continues the node it was one step earlier, or itself when the horizon did not
//! move); [`RecedingHorizon::shift_warm_start`] shifts the previous solution onto the new nodes;
//! [`RecedingHorizon::reshape`] removes the nodes that left (into a pool) and inserts the new ones
//! (from the pool when one of the same shape is there). After the pool has seen every shape,
//! nothing allocates.

use crate::error::Result;
use crate::linalg::DVector;
use crate::problem::{Node, ShootingProblem};
use std::collections::VecDeque;

/// The kind of a node of a receding horizon, as the caller names it.
pub trait HorizonNode: Clone + PartialEq {
    /// The same node one step later (its index one less), if it still exists.
    fn shifted(&self) -> Option<Self>;
    /// Whether a node of kind `other` can be recycled as one of this kind (same model type and
    /// sizes; its description is then rewritten, e.g. by [`ShootingProblem::update_model`]).
    fn same_shape(&self, other: &Self) -> bool;
    /// The node's control size.
    fn nu(&self) -> usize;
}

/// The node kinds parallel to a problem's running nodes, the pool of recycled nodes and the
/// warm-start buffers of a receding horizon.
pub struct RecedingHorizon<K> {
    kinds: VecDeque<K>,
    spares: Vec<(K, Node)>,
    xs: Vec<DVector<f64>>,
    us: Vec<DVector<f64>>,
    spare_us: Vec<DVector<f64>>,
    /// For each new node, the previous node it continues.
    source: Vec<Option<usize>>,
    /// For each previous node, whether it is kept.
    kept: Vec<bool>,
}

impl<K: HorizonNode> RecedingHorizon<K> {
    /// The horizon of a freshly built problem: `kinds` of its running nodes, in order, and the
    /// first warm start `(xs, us)`.
    pub fn new(kinds: impl IntoIterator<Item = K>, xs: Vec<DVector<f64>>, us: Vec<DVector<f64>>) -> Self {
        let kinds: VecDeque<K> = kinds.into_iter().collect();
        let mut with_room = VecDeque::with_capacity(kinds.len() + 8);
        with_room.extend(kinds);
        Self {
            kinds: with_room,
            spares: Vec::new(),
            xs,
            us,
            spare_us: Vec::new(),
            source: Vec::new(),
            kept: Vec::new(),
        }
    }

    /// The kinds of the problem's running nodes.
    pub fn kinds(&self) -> &VecDeque<K> {
        &self.kinds
    }

    /// The warm start of a horizon of `len` running nodes: `len + 1` states and `len` controls.
    pub fn warm_start(&self, len: usize) -> (&[DVector<f64>], &[DVector<f64>]) {
        (&self.xs[..len + 1], &self.us[..len])
    }

    /// Sets the first state of the warm start (the new `x0`).
    pub fn set_first_state(&mut self, x0: &DVector<f64>) {
        self.xs[0].copy_from(x0);
    }

    /// Matches `layout` with the current kinds: each new node continues the previous node it was
    /// one step earlier (or the same node when the layout is unchanged); previous nodes that left,
    /// or have no counterpart, are to be removed; new nodes inserted. Returns false when no
    /// previous node can be kept (the problem should be rebuilt).
    pub fn align(&mut self, layout: &[K]) -> bool {
        let old = self.kinds.len();
        let unchanged = old == layout.len() && self.kinds.iter().zip(layout).all(|(k, l)| k == l);
        self.source.clear();
        self.kept.clear();
        self.kept.resize(old, false);
        if unchanged {
            self.source.extend((0..old).map(Some));
            self.kept.iter_mut().for_each(|k| *k = true);
            return true;
        }
        let kinds = &self.kinds;
        let continues = |i: usize, l: &K| kinds[i].shifted().as_ref() == Some(l);
        let mut i = 0;
        for l in layout {
            while i < old && kinds[i].shifted().is_none() {
                i += 1;
            }
            if i < old && continues(i, l) {
                self.source.push(Some(i));
                self.kept[i] = true;
                i += 1;
            } else if i + 1 < old && continues(i + 1, l) {
                self.source.push(Some(i + 1));
                self.kept[i + 1] = true;
                i += 2;
            } else {
                self.source.push(None);
            }
        }
        self.kept.iter().any(|k| *k)
    }

    /// After [`Self::align`]: the warm start of `layout` from the previous solution `(pxs, pus)`
    /// (of the previous kinds): a continued node takes its source's state and control; a new
    /// node gets `default_control(kind, u)` and `fresh_state(kind, x, last)` (`kind` `None` for
    /// the terminal state; `last` the previous terminal state, when there is a previous solution).
    /// States have `nx` entries.
    pub fn shift_warm_start(
        &mut self,
        layout: &[K],
        (pxs, pus): (&[DVector<f64>], &[DVector<f64>]),
        nx: usize,
        mut default_control: impl FnMut(&K, &mut DVector<f64>),
        mut fresh_state: impl FnMut(Option<&K>, &mut DVector<f64>, Option<&DVector<f64>>),
    ) {
        let old = self.kinds.len();
        let have = pxs.len() == old + 1 && pus.len() == old;
        for j in 0..layout.len() {
            let nu = layout[j].nu();
            if j >= self.us.len() {
                self.us.push(DVector::zeros(nu));
            }
            if self.us[j].len() != nu {
                let fresh = match self.spare_us.iter().position(|v| v.len() == nu) {
                    Some(i) => self.spare_us.swap_remove(i),
                    None => DVector::zeros(nu),
                };
                let old_u = std::mem::replace(&mut self.us[j], fresh);
                self.spare_us.push(old_u);
            }
            match self.source[j] {
                Some(i) if have => self.us[j].copy_from(&pus[i]),
                _ => default_control(&layout[j], &mut self.us[j]),
            }
        }
        while self.xs.len() < layout.len() + 1 {
            self.xs.push(DVector::zeros(nx));
        }
        for j in 0..=layout.len() {
            let src = if j == layout.len() { Some(old) } else { self.source[j] };
            match src {
                Some(i) if have => self.xs[j].copy_from(&pxs[i]),
                _ => fresh_state(layout.get(j), &mut self.xs[j], have.then(|| &pxs[old])),
            }
        }
    }

    /// After [`Self::align`]: removes from `problem` the previous nodes that are not kept (into
    /// the pool) and inserts the new ones of `layout`, from the pool when one of the same shape is
    /// there and from `new_node` otherwise; the kinds become `layout`. The caller then rewrites
    /// every node's description for the new cycle.
    pub fn reshape(
        &mut self,
        problem: &mut ShootingProblem,
        layout: &[K],
        mut new_node: impl FnMut(&K) -> Result<Node>,
    ) -> Result<()> {
        let old = self.kinds.len();
        // from the back, so indices stay valid
        for i in (0..old).rev() {
            if !self.kept[i] {
                let node = problem.remove_node(i)?;
                if let Some(kind) = self.kinds.remove(i) {
                    self.spares.push((kind, node));
                }
            }
        }
        // in order, so positions match the layout
        for j in 0..layout.len() {
            if self.source[j].is_some() {
                continue;
            }
            let kind = layout[j].clone();
            let node = match self.spares.iter().position(|(k, _)| k.same_shape(&kind)) {
                Some(i) => self.spares.swap_remove(i).1,
                None => new_node(&kind)?,
            };
            problem.insert_node(j, node)?;
            self.kinds.insert(j, kind);
        }
        for (e, l) in self.kinds.iter_mut().zip(layout) {
            *e = l.clone();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::{ActionData, ActionModel};
    use crate::state::{StateManifold, VectorState};
    use std::sync::Arc;

    /// `x⁺ = x + Σu` on ℝ, no cost: a node whose only feature is its control size.
    struct Sized1 {
        state: Arc<dyn StateManifold>,
        nu: usize,
    }

    impl ActionModel for Sized1 {
        fn state(&self) -> &Arc<dyn StateManifold> {
            &self.state
        }
        fn nu(&self) -> usize {
            self.nu
        }
        fn create_data(&self) -> ActionData {
            ActionData::for_model(self)
        }
        fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
            d.xnext[0] = x[0] + u.iter().sum::<f64>();
        }
        fn calc_diff(&self, _d: &mut ActionData, _x: &[f64], _u: &[f64]) {}
    }

    /// Node `k` of the horizon with `nu` controls.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct Kind {
        k: usize,
        nu: usize,
    }

    impl HorizonNode for Kind {
        fn shifted(&self) -> Option<Self> {
            Some(Kind { k: self.k.checked_sub(1)?, nu: self.nu })
        }
        fn same_shape(&self, other: &Self) -> bool {
            self.nu == other.nu
        }
        fn nu(&self) -> usize {
            self.nu
        }
    }

    fn node(nu: usize) -> Node {
        Node::new(Arc::new(Sized1 { state: Arc::new(VectorState::new(1)), nu }))
    }

    fn kinds(nus: &[usize]) -> Vec<Kind> {
        nus.iter().enumerate().map(|(k, &nu)| Kind { k, nu }).collect()
    }

    fn problem(nus: &[usize]) -> ShootingProblem {
        let models = nus.iter().map(|&nu| node(nu).model().clone()).collect();
        ShootingProblem::new(DVector::zeros(1), models, node(0).model().clone()).unwrap()
    }

    fn nus(pb: &ShootingProblem) -> Vec<usize> {
        (0..pb.horizon()).map(|k| pb.nu(k)).collect()
    }

    fn warm(nus: &[usize]) -> (Vec<DVector<f64>>, Vec<DVector<f64>>) {
        let xs = (0..=nus.len()).map(|j| DVector::from_element(1, j as f64)).collect();
        let us = nus.iter().enumerate().map(|(j, &nu)| DVector::from_element(nu, 10.0 + j as f64)).collect();
        (xs, us)
    }

    #[test]
    fn a_shift_by_one_keeps_the_continued_nodes_and_recycles_the_dropped_ones() {
        let first = [1, 2, 1];
        let mut pb = problem(&first);
        let (xs, us) = warm(&first);
        let mut h = RecedingHorizon::new(kinds(&first), xs, us);
        // one step later: node k continues node k + 1, a new node of 2 controls at the end
        let second = kinds(&[2, 1, 2]);
        assert!(h.align(&second));
        let mut built = 0;
        h.reshape(&mut pb, &second, |k| {
            built += 1;
            Ok(node(k.nu))
        })
        .unwrap();
        assert_eq!((nus(&pb), built), (vec![2, 1, 2], 1), "no spare of 2 controls yet");
        assert_eq!(h.kinds().iter().copied().collect::<Vec<_>>(), second);
        // again: the dropped node of 2 controls is in the pool, and so is the one of 1 control
        let third = kinds(&[1, 2, 1]);
        assert!(h.align(&third));
        h.reshape(&mut pb, &third, |_| panic!("the pool has a node of every shape")).unwrap();
        assert_eq!(nus(&pb), vec![1, 2, 1]);
    }

    #[test]
    fn an_unchanged_layout_keeps_every_node_and_an_unrelated_one_keeps_none() {
        let first = [1, 2, 1];
        let mut h = RecedingHorizon::new(kinds(&first), warm(&first).0, warm(&first).1);
        assert!(h.align(&kinds(&first)));
        let mut pb = problem(&first);
        h.reshape(&mut pb, &kinds(&first), |_| panic!("nothing to insert")).unwrap();
        assert_eq!(nus(&pb), first.to_vec());
        let unrelated: Vec<Kind> = (0..3).map(|k| Kind { k: k + 10, nu: 1 }).collect();
        assert!(!h.align(&unrelated));
    }

    #[test]
    fn the_warm_start_moves_with_the_nodes_and_new_ones_get_the_defaults() {
        let first = [1, 2, 1];
        let (xs, us) = warm(&first);
        let (pxs, pus) = (xs.clone(), us.clone());
        let mut h = RecedingHorizon::new(kinds(&first), xs, us);
        let second = kinds(&[2, 1, 2]);
        assert!(h.align(&second));
        h.shift_warm_start(
            &second,
            (&pxs, &pus),
            1,
            |k, u| u.fill(-(k.k as f64)),
            |k, x, last| x[0] = 100.0 + k.map_or(-1.0, |k| k.k as f64) + last.map_or(0.0, |l| l[0]),
        );
        let (xs, us) = h.warm_start(3);
        // nodes 0 and 1 continue previous nodes 1 and 2; node 2 is new; the terminal state continues
        assert_eq!(us[0].as_slice(), pus[1].as_slice());
        assert_eq!(us[1].as_slice(), pus[2].as_slice());
        assert_eq!(us[2].as_slice(), &[-2.0, -2.0]);
        assert_eq!([xs[0][0], xs[1][0], xs[2][0], xs[3][0]], [1.0, 2.0, 100.0 + 2.0 + 3.0, 3.0]);
        // without a previous solution every node gets the defaults
        assert!(h.align(&second));
        h.shift_warm_start(&second, (&[], &[]), 1, |_, u| u.fill(7.0), |_, x, last| x[0] = last.map_or(-5.0, |l| l[0]));
        let (xs, us) = h.warm_start(3);
        assert!(us.iter().all(|u| u.iter().all(|v| *v == 7.0)) && xs.iter().all(|x| x[0] == -5.0));
    }
}
