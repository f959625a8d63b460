//! Work that would freeze the window (reading a big mesh, coordinates of every vertex after a
//! hull change) runs on its own thread; the UI polls for the result once per frame.

use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

/// What a finished task wakes: the window implements it by asking for a frame.
pub trait Wake: std::fmt::Debug + Send + Sync {
    fn wake(&self);
}

/// Wakes the UI when a task finishes, so a result shows without waiting for the next input.
pub type Waker = Option<Arc<dyn Wake>>;

/// One piece of work on a worker thread.
#[derive(Debug)]
pub struct Task<T> {
    receiver: mpsc::Receiver<T>,
    started: Instant,
    /// What the progress indicator says, e.g. "Reading bunny.ply".
    pub label: String,
}

/// What a poll finds.
#[derive(Debug)]
pub enum Poll<T> {
    Pending,
    Done(T),
    /// The worker panicked: a bug, reported instead of hanging forever.
    Lost,
}

impl<T: Send + 'static> Task<T> {
    pub fn spawn(label: String, waker: &Waker, work: impl FnOnce() -> T + Send + 'static) -> Self {
        let (sender, receiver) = mpsc::channel();
        let waker = waker.clone();
        std::thread::spawn(move || {
            // The receiver may be gone (the result was superseded); nothing to do then.
            let _ = sender.send(work());
            if let Some(waker) = waker {
                waker.wake();
            }
        });
        Self {
            receiver,
            started: Instant::now(),
            label,
        }
    }

    pub fn poll(&self) -> Poll<T> {
        match self.receiver.try_recv() {
            Ok(value) => Poll::Done(value),
            Err(mpsc::TryRecvError::Empty) => Poll::Pending,
            Err(mpsc::TryRecvError::Disconnected) => Poll::Lost,
        }
    }

    /// Blocks until the task is done (tests and scripted runs).
    pub fn wait(&self) -> Poll<T> {
        self.receiver.recv().map_or(Poll::Lost, Poll::Done)
    }

    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    pub fn started(&self) -> Instant {
        self.started
    }
}
