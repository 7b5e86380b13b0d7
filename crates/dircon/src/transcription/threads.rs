//! Work over the blocks on the Hessian's threads.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `f(workspace, b, &mut items[b])` for every block `b`, one thread per
/// workspace, each thread taking the next block not yet taken.
///
/// The blocks' costs differ severalfold (a mode's dynamics, its collocation,
/// a contact row's): a fixed split, every second block to each thread, left
/// one thread 1-3 ms behind the other on a Hessian of 8-18 ms (measured on
/// the default gait). Which thread computes a block does not change its
/// value, so the results do not depend on the schedule.
pub(super) fn for_each_block<W, T, F>(workspaces: &mut [W], items: &mut [T], f: F)
where
    W: Send,
    T: Send,
    F: Fn(&mut W, usize, &mut T) + Sync,
{
    let next = AtomicUsize::new(0);
    // One lock per item, each taken once by the one thread that drew its
    // index: never contended, the price of handing out `&mut` safely.
    let slots: Vec<Mutex<&mut T>> = items.iter_mut().map(Mutex::new).collect();
    std::thread::scope(|scope| {
        for ws in workspaces.iter_mut() {
            let (f, next, slots) = (&f, &next, &slots);
            scope.spawn(move || {
                loop {
                    let b = next.fetch_add(1, Ordering::Relaxed);
                    let Some(slot) = slots.get(b) else { break };
                    let mut item = slot.lock().unwrap_or_else(|e| e.into_inner());
                    f(ws, b, &mut item);
                }
            });
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_is_computed_once_with_its_own_index() {
        let mut workspaces = vec![0usize; 2];
        let mut items = vec![usize::MAX; 37];
        for_each_block(&mut workspaces, &mut items, |ws, b, item| {
            *ws += 1;
            *item = b;
        });
        assert_eq!(items, (0..37).collect::<Vec<_>>());
        assert_eq!(workspaces.iter().sum::<usize>(), 37);
    }
}
