//! A stable sort compiled once for every element type.
//!
//! `slice::sort_by` is generic over the element and the comparison, so
//! each call site compiles its own merge sort (about 3 KB of the page's
//! wasm each). [`sort_by`] sorts the indices instead, through one
//! `usize` sort with its comparison behind a vtable, and then moves the
//! elements into that order. The order is the one `sort_by` gives, ties
//! included: a stable sort of the indices by the same comparison.

use std::cmp::Ordering;

/// Sorts `v` by `cmp`, stably, as `v.sort_by(cmp)` does.
pub fn sort_by<T>(v: &mut Vec<T>, cmp: impl Fn(&T, &T) -> Ordering) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    sort_indices(&mut order, &|a, b| cmp(&v[a], &v[b]));
    let mut slots: Vec<Option<T>> = std::mem::take(v).into_iter().map(Some).collect();
    // `order` is a permutation, so every slot is taken exactly once.
    v.extend(order.into_iter().filter_map(|i| slots[i].take()));
}

/// Sorts `v` by the key `key` gives, stably, as `v.sort_by_key(key)` does.
pub fn sort_by_key<T, K: Ord>(v: &mut Vec<T>, key: impl Fn(&T) -> K) {
    sort_by(v, |a, b| key(a).cmp(&key(b)));
}

fn sort_indices(order: &mut [usize], cmp: &dyn Fn(usize, usize) -> Ordering) {
    order.sort_by(|&a, &b| cmp(a, b));
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // Keys from a small range, so that most inputs have ties: the
        // payload (the original position) shows whether ties kept their
        // order. Exact equality: both sides only move the same values.
        #[test]
        fn same_order_as_the_standard_stable_sort(keys in prop::collection::vec(0u8..6, 0..60)) {
            let items: Vec<(u8, usize)> = keys.iter().copied().zip(0..).collect();
            let mut ours = items.clone();
            sort_by(&mut ours, |a, b| a.0.cmp(&b.0));
            let mut std_sorted = items.clone();
            std_sorted.sort_by_key(|a| a.0);
            prop_assert_eq!(&ours, &std_sorted);
            let mut by_key = items;
            sort_by_key(&mut by_key, |a| a.0);
            prop_assert_eq!(by_key, std_sorted);
        }

        #[test]
        fn floats_by_total_order(xs in prop::collection::vec(-1e3f64..1e3, 0..40)) {
            let mut ours = xs.clone();
            sort_by(&mut ours, f64::total_cmp);
            let mut std_sorted = xs;
            std_sorted.sort_by(f64::total_cmp);
            prop_assert_eq!(
                ours.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                std_sorted.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
    }
}
