//! Work split over the machine's cores with scoped threads: what a load of a large model
//! does on every element (parsing chunks of an OBJ, face normals) runs on all of them.

/// The threads the work uses: the machine's parallelism.
pub(crate) fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// Runs `work` on each item, one scoped thread an item past the first (run here).
pub(crate) fn each<T: Sync, R: Send>(items: &[T], work: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    if items.len() <= 1 {
        return items.iter().enumerate().map(|(i, item)| work(i, item)).collect();
    }
    std::thread::scope(|scope| {
        let work = &work;
        let handles: Vec<_> =
            items.iter().enumerate().skip(1).map(|(i, item)| scope.spawn(move || work(i, item))).collect();
        let mut results = vec![work(0, &items[0])];
        // A panic in a thread is a bug: carried on rather than hidden.
        results
            .extend(handles.into_iter().map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))));
        results
    })
}

/// `(0..count).map(f).collect()`, computed in one contiguous range a thread (the same result:
/// each element is computed on its own). Under 32,768 elements, on this thread.
pub(crate) fn map<R: Send>(count: usize, f: impl Fn(usize) -> R + Sync) -> Vec<R> {
    let pieces = if count < 32_768 { 1 } else { threads() };
    if pieces <= 1 {
        return (0..count).map(f).collect();
    }
    let size = count.div_ceil(pieces);
    let ranges: Vec<std::ops::Range<usize>> =
        (0..pieces).map(|k| (k * size).min(count)..((k + 1) * size).min(count)).collect();
    let parts = each(&ranges, |_, range| range.clone().map(&f).collect::<Vec<R>>());
    let mut out = Vec::with_capacity(count);
    for part in parts {
        out.extend(part);
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn map_equals_the_sequential_map() {
        for count in [0, 1, 5, 32_767, 32_768, 100_003] {
            assert_eq!(super::map(count, |i| i * 3), (0..count).map(|i| i * 3).collect::<Vec<_>>());
        }
        assert_eq!(super::each(&[1, 2, 3], |i, x| i + x), vec![1, 3, 5]);
    }
}
