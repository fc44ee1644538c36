//! Every object against every other: O(n^2) pairs, O(n) queries. The oracle and the baseline.

use glam::{Vec2, Vec3};

use super::cells::NIL;
use super::{
    check_sphere, circle_overlaps_box, circle_overlaps_segment, circles_overlap, ordered,
    BroadPhase, ObjectId, QuadtreeError,
};

/// Objects in dense parallel arrays (removal swaps the last one into the hole), tested
/// exhaustively with the same exact tests as the [`super::Quadtree`].
#[derive(Debug, Clone, Default)]
pub struct BruteForce {
    centre: Vec<Vec2>,
    radius: Vec<f32>,
    user: Vec<u32>,
    /// Dense index -> slot.
    slot: Vec<u32>,
    /// Slot -> dense index, `NIL` for a free slot.
    dense: Vec<u32>,
    free: Vec<u32>,
}

impl BruteForce {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    fn live(&self, id: ObjectId) -> Result<usize, QuadtreeError> {
        match self.dense.get(id.0 as usize) {
            Some(&d) if d != NIL => Ok(d as usize),
            _ => Err(QuadtreeError::UnknownObject { id }),
        }
    }

    fn each(&self, mut f: impl FnMut(Vec2, f32) -> bool, out: &mut Vec<u32>) {
        for ((&c, &r), &u) in self.centre.iter().zip(&self.radius).zip(&self.user) {
            if f(c, r) {
                out.push(u);
            }
        }
    }
}

impl BroadPhase for BruteForce {
    fn insert(&mut self, centre: Vec3, radius: f32, user: u32) -> Result<ObjectId, QuadtreeError> {
        let c = check_sphere(centre, radius)?;
        let dense = u32::try_from(self.centre.len()).map_err(|_| QuadtreeError::TooManyObjects)?;
        let slot = match self.free.pop() {
            Some(s) => s,
            None => {
                let s =
                    u32::try_from(self.dense.len()).map_err(|_| QuadtreeError::TooManyObjects)?;
                if s == NIL {
                    return Err(QuadtreeError::TooManyObjects);
                }
                self.dense.push(NIL);
                s
            }
        };
        self.dense[slot as usize] = dense;
        self.centre.push(c);
        self.radius.push(radius);
        self.user.push(user);
        self.slot.push(slot);
        Ok(ObjectId(slot))
    }

    fn move_object(
        &mut self,
        id: ObjectId,
        centre: Vec3,
        radius: f32,
    ) -> Result<(), QuadtreeError> {
        let d = self.live(id)?;
        self.centre[d] = check_sphere(centre, radius)?;
        self.radius[d] = radius;
        Ok(())
    }

    fn remove(&mut self, id: ObjectId) -> Result<u32, QuadtreeError> {
        let d = self.live(id)?;
        let user = self.user.swap_remove(d);
        self.centre.swap_remove(d);
        self.radius.swap_remove(d);
        self.slot.swap_remove(d);
        if let Some(&moved) = self.slot.get(d) {
            self.dense[moved as usize] = d as u32;
        }
        self.dense[id.0 as usize] = NIL;
        self.free.push(id.0);
        Ok(user)
    }

    fn len(&self) -> usize {
        self.centre.len()
    }

    fn for_each_pair<F: FnMut(u32, u32)>(&self, mut f: F) {
        for i in 0..self.centre.len() {
            let (ci, ri) = (self.centre[i], self.radius[i]);
            let rest = (i + 1)..self.centre.len();
            for ((&cj, &rj), &uj) in self.centre[rest.clone()]
                .iter()
                .zip(&self.radius[rest.clone()])
                .zip(&self.user[rest])
            {
                if circles_overlap(ci, ri, cj, rj) {
                    let (p, q) = ordered(self.user[i], uj);
                    f(p, q);
                }
            }
        }
    }

    fn query_circle(&self, centre: Vec2, radius: f32, out: &mut Vec<u32>) {
        if centre.is_finite() && radius >= 0.0 {
            self.each(|c, r| circles_overlap(c, r, centre, radius), out);
        }
    }

    fn query_box(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        self.each(|c, r| circle_overlaps_box(c, r, min, max), out);
    }

    fn query_ray(&self, origin: Vec2, dir: Vec2, max_t: f32, out: &mut Vec<u32>) {
        if origin.is_finite() && dir.is_finite() {
            self.each(
                |c, r| circle_overlaps_segment(c, r, origin, dir, max_t),
                out,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swap_remove_keeps_handles_valid() {
        let mut b = BruteForce::new();
        let ids: Vec<_> = (0..4)
            .map(|i| b.insert(Vec3::new(i as f32, 0.0, 0.0), 0.6, i).unwrap())
            .collect();
        assert_eq!(b.remove(ids[0]), Ok(0));
        assert!(b.remove(ids[0]).is_err());
        // ids[3] was swapped into the hole and still works.
        b.move_object(ids[3], Vec3::new(2.0, 0.0, 2.0), 0.6)
            .unwrap();
        let mut pairs = Vec::new();
        b.pairs_into(&mut pairs);
        pairs.sort_unstable();
        assert_eq!(pairs, vec![(1, 2)]);
        assert_eq!(b.insert(Vec3::ZERO, 1.0, 9).unwrap(), ids[0]);
        assert_eq!(b.len(), 4);
    }
}
