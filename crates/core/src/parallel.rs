//! The thread pool the reduction uses: rayon's with the `parallel` feature, none without. Every
//! helper gives the same result whatever the number of threads (work is split by index, and the
//! pieces are put back in index order).

/// Below this many items, work stays on the calling thread.
#[cfg(any(feature = "parallel", test))]
const MIN_CHUNK: usize = 1 << 14;

/// The number of threads the pool runs (1 without the `parallel` feature).
#[cfg(feature = "parallel")]
pub(crate) fn workers() -> usize {
    rayon::current_num_threads()
}

/// The number of threads the pool runs (1 without the `parallel` feature).
#[cfg(not(feature = "parallel"))]
pub(crate) fn workers() -> usize {
    1
}

/// `(a(), b())`, the two on different threads when `parallel` and the pool has more than one.
#[cfg(feature = "parallel")]
pub(crate) fn join<A: Send, B: Send>(
    parallel: bool,
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    if parallel {
        rayon::join(a, b)
    } else {
        (a(), b())
    }
}

/// `(a(), b())`, one after the other.
#[cfg(not(feature = "parallel"))]
pub(crate) fn join<A, B>(_parallel: bool, a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

/// Refills `out` with `f(0), …, f(n − 1)`, in index ranges on the pool when `parallel` (and `n`
/// is large enough to pay for it).
#[cfg(feature = "parallel")]
pub(crate) fn map_into<T: Send>(
    out: &mut Vec<T>,
    n: usize,
    parallel: bool,
    f: impl Fn(usize) -> T + Sync + Send,
) {
    use rayon::prelude::*;
    if on_pool(n, parallel) {
        (0..n)
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(f)
            .collect_into_vec(out);
    } else {
        out.clear();
        out.extend((0..n).map(f));
    }
}

/// Refills `out` with `f(0), …, f(n − 1)` (sequential build).
#[cfg(not(feature = "parallel"))]
pub(crate) fn map_into<T: Send>(
    out: &mut Vec<T>,
    n: usize,
    _parallel: bool,
    f: impl Fn(usize) -> T + Sync + Send,
) {
    out.clear();
    out.extend((0..n).map(f));
}

/// Whether `n` items go to the pool: asked for, enough of them to pay for it, more than one
/// worker.
#[cfg(feature = "parallel")]
fn on_pool(n: usize, parallel: bool) -> bool {
    parallel && n >= 2 * MIN_CHUNK && workers() > 1
}

/// The length of the index ranges `n` items are split into on the pool: about four per
/// worker, none shorter than `MIN_CHUNK`.
#[cfg(feature = "parallel")]
fn chunk_len(n: usize) -> usize {
    n.div_ceil(4 * workers()).max(MIN_CHUNK)
}

/// `f(start, chunk)` for consecutive index ranges of `a` (on the pool when `parallel`).
#[cfg(feature = "parallel")]
pub(crate) fn for_chunks<A: Send>(a: &mut [A], parallel: bool, f: impl Fn(usize, &mut [A]) + Sync + Send) {
    use rayon::prelude::*;
    let n = a.len();
    if on_pool(n, parallel) {
        let len = chunk_len(n);
        a.par_chunks_mut(len).enumerate().for_each(|(k, a)| f(k * len, a));
    } else {
        f(0, a);
    }
}

/// `f(0, a)`: the whole range at once (sequential build).
#[cfg(not(feature = "parallel"))]
pub(crate) fn for_chunks<A: Send>(a: &mut [A], _parallel: bool, f: impl Fn(usize, &mut [A]) + Sync + Send) {
    f(0, a);
}

/// `f(start, chunks…)` for consecutive index ranges of the equally long slices `a`, `b`, `c`
/// (on the pool when `parallel`), each range's result in index order.
#[cfg(feature = "parallel")]
pub(crate) fn for_chunks3<A: Send, B: Send, C: Send, R: Send>(
    (a, b, c): (&mut [A], &mut [B], &mut [C]),
    parallel: bool,
    f: impl Fn(usize, &mut [A], &mut [B], &mut [C]) -> R + Sync + Send,
) -> Vec<R> {
    use rayon::prelude::*;
    let n = a.len();
    if on_pool(n, parallel) {
        let len = chunk_len(n);
        a.par_chunks_mut(len)
            .zip(b.par_chunks_mut(len))
            .zip(c.par_chunks_mut(len))
            .enumerate()
            .map(|(k, ((a, b), c))| f(k * len, a, b, c))
            .collect()
    } else {
        vec![f(0, a, b, c)]
    }
}

/// `f(0, a, b, c)`: the whole range at once (sequential build).
#[cfg(not(feature = "parallel"))]
pub(crate) fn for_chunks3<A: Send, B: Send, C: Send, R: Send>(
    (a, b, c): (&mut [A], &mut [B], &mut [C]),
    _parallel: bool,
    f: impl Fn(usize, &mut [A], &mut [B], &mut [C]) -> R + Sync + Send,
) -> Vec<R> {
    vec![f(0, a, b, c)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_and_sequential_give_the_same() {
        let n = 5 * MIN_CHUNK + 17;
        let (mut par, mut seq) = (Vec::new(), Vec::new());
        map_into(&mut par, n, true, |i| (i * 7919) % 1013);
        map_into(&mut seq, n, false, |i| (i * 7919) % 1013);
        assert_eq!(par, seq);
        assert_eq!(par[n - 1], ((n - 1) * 7919) % 1013);
        let (mut a, mut b, mut c) = (vec![0u32; n], vec![0u8; n], vec![false; n]);
        let sums = for_chunks3((&mut a, &mut b, &mut c), true, |start, a, b, c| {
            for k in 0..a.len() {
                a[k] = (start + k) as u32;
                b[k] = ((start + k) % 3) as u8;
                c[k] = (start + k) % 2 == 0;
            }
            a.len()
        });
        assert_eq!(sums.iter().sum::<usize>(), n);
        let mut d = vec![0usize; n];
        for_chunks(&mut d, true, |start, d| {
            for (k, x) in d.iter_mut().enumerate() {
                *x = (start + k) * 3;
            }
        });
        assert!(d.iter().enumerate().all(|(i, &x)| x == 3 * i));
        assert!(a.iter().enumerate().all(|(i, &x)| x as usize == i));
        assert_eq!(b[n - 1] as usize, (n - 1) % 3);
        assert!(c[0] && !c[1]);
    }
}
