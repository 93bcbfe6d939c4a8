//! Short lists in one flat array: the bodies of each cell, the neighbours
//! of each body.

/// Short lists in one flat array: list `c` is `items[c·cap .. c·cap + len[c]]`.
/// A full list doubles every list's capacity (items keep their slots), so
/// there is no allocation per event and no pointer to follow per list.
#[derive(Clone, Debug)]
pub(crate) struct Lists {
    cap: usize,
    len: Vec<u32>,
    items: Vec<u32>,
}

impl Lists {
    /// `lists` empty lists, with room for `cap` items each.
    pub fn new(lists: usize, cap: usize) -> Lists {
        Lists { cap, len: vec![0; lists], items: vec![0; lists * cap] }
    }

    /// `lists` empty lists with the capacity these have grown to.
    pub fn emptied(&self, lists: usize) -> Lists {
        Lists::new(lists, self.cap)
    }

    /// List `c`.
    #[inline]
    pub fn get(&self, c: usize) -> &[u32] {
        let start = c * self.cap;
        &self.items[start..start + self.len[c] as usize]
    }

    /// List `c`, mutable.
    #[inline]
    pub fn row_mut(&mut self, c: usize) -> &mut [u32] {
        let start = c * self.cap;
        &mut self.items[start..start + self.len[c] as usize]
    }

    /// Appends `i` to list `c`; returns its slot.
    pub fn push(&mut self, c: usize, i: u32) -> u32 {
        let slot = self.len[c] as usize;
        if slot == self.cap {
            let cap = 2 * self.cap;
            let mut items = vec![0; self.len.len() * cap];
            for (k, &l) in self.len.iter().enumerate() {
                let l = l as usize;
                items[k * cap..k * cap + l].copy_from_slice(&self.items[k * self.cap..k * self.cap + l]);
            }
            self.items = items;
            self.cap = cap;
        }
        self.items[c * self.cap + slot] = i;
        self.len[c] += 1;
        slot as u32
    }

    /// Empties list `c`.
    pub fn clear(&mut self, c: usize) {
        self.len[c] = 0;
    }

    /// Removes the entry in `slot` of list `c` by moving the last one there;
    /// returns the moved entry, if any.
    pub fn swap_remove(&mut self, c: usize, slot: u32) -> Option<u32> {
        let last = self.len[c] - 1;
        self.len[c] = last;
        let base = c * self.cap;
        if slot < last {
            let moved = self.items[base + last as usize];
            self.items[base + slot as usize] = moved;
            Some(moved)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_list_doubles_the_capacity_and_keeps_every_slot() {
        let mut g = Lists::new(3, 8);
        let slots: Vec<u32> = (0..20).map(|i| g.push(1, i)).collect();
        g.push(0, 99);
        assert_eq!(slots, (0..20).collect::<Vec<u32>>());
        assert_eq!(g.get(1), (0..20).collect::<Vec<u32>>().as_slice());
        assert_eq!(g.get(0), &[99]);
        assert_eq!(g.swap_remove(1, 3), Some(19));
        assert_eq!(g.get(1)[3], 19);
        assert_eq!(g.swap_remove(1, 18), None);
        assert_eq!(g.get(1).len(), 18);
    }
}
