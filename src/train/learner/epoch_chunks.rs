//! A training loader that shows each Learner epoch the next chunk of one long pass over
//! pre-drawn samples, so a training of hours checkpoints (and resumes) every chunk instead of
//! only at its end.

use burn::data::dataloader::{DataLoader, DataLoaderIterator};
use burn::prelude::Device;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Chunk `i` is epoch `i + 1`'s whole data; the epoch counter is shared by the loader's copies
/// (the Learner moves it to its device once, then asks it for one iterator an epoch).
pub struct EpochChunks<O> {
    chunks: Vec<Arc<dyn DataLoader<O>>>,
    next: Arc<AtomicUsize>,
}

impl<O> EpochChunks<O> {
    /// A loader over `chunks` whose first epoch will be `starting_epoch + 1` (a Learner resumed
    /// from the checkpoint of `starting_epoch`).
    pub fn new(chunks: Vec<Arc<dyn DataLoader<O>>>, starting_epoch: usize) -> Self {
        assert!(!chunks.is_empty(), "a training of at least one chunk");
        Self {
            chunks,
            next: Arc::new(AtomicUsize::new(starting_epoch)),
        }
    }

    /// Chunk `index` (the last one again, were more epochs asked for than there are chunks).
    fn chunk(&self, index: usize) -> &Arc<dyn DataLoader<O>> {
        &self.chunks[index.min(self.chunks.len() - 1)]
    }

    fn map(&self, f: impl Fn(&Arc<dyn DataLoader<O>>) -> Arc<dyn DataLoader<O>>) -> Self {
        Self {
            chunks: self.chunks.iter().map(f).collect(),
            next: self.next.clone(),
        }
    }
}

impl<O: Send + 'static> DataLoader<O> for EpochChunks<O> {
    fn iter<'a>(&'a self) -> Box<dyn DataLoaderIterator<O> + 'a> {
        self.chunk(self.next.fetch_add(1, Ordering::SeqCst)).iter()
    }

    fn num_items(&self) -> usize {
        // The chunk of the epoch about to run.
        self.chunk(self.next.load(Ordering::SeqCst)).num_items()
    }

    fn to_device(&self, device: &Device) -> Arc<dyn DataLoader<O>> {
        Arc::new(self.map(|chunk| chunk.to_device(device)))
    }

    fn slice(&self, start: usize, end: usize) -> Arc<dyn DataLoader<O>> {
        Arc::new(self.map(|chunk| chunk.slice(start, end)))
    }
}

/// `items` cut into the fewest chunks of at most `max_batches` batches of `batch_size`, their
/// sizes differing by at most one batch, in order.
pub fn chunked<I>(items: Vec<I>, batch_size: usize, max_batches: usize) -> Vec<Vec<I>> {
    let batches = items.len().div_ceil(batch_size.max(1));
    let count = batches.div_ceil(max_batches.max(1)).max(1);
    let mut chunks = Vec::with_capacity(count);
    let mut rest = items.into_iter();
    for chunk in 0..count {
        let these_batches = batches / count + usize::from(chunk < batches % count);
        chunks.push(rest.by_ref().take(these_batches * batch_size).collect());
    }
    chunks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_keep_the_order_and_hold_whole_batches_of_nearly_equal_count() {
        let chunks = chunked((0..23).collect::<Vec<_>>(), 2, 5);
        // 12 batches (the last of one item) in 3 chunks of 4 batches.
        let sizes: Vec<usize> = chunks.iter().map(Vec::len).collect();
        assert_eq!(sizes, vec![8, 8, 7]);
        assert_eq!(chunks.concat(), (0..23).collect::<Vec<_>>());
        assert_eq!(chunked(vec![1, 2, 3], 4, 10), vec![vec![1, 2, 3]]);
        assert_eq!(chunked(Vec::<u8>::new(), 4, 10), vec![Vec::<u8>::new()]);
    }
}
