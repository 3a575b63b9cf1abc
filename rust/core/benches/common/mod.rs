//! Shared by the criterion benches: a measurement in thread CPU time.
use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// Thread CPU time in ns (`CLOCK_THREAD_CPUTIME_ID`): on a machine shared with other jobs it
/// counts the time this thread ran, not the time it waited for a core.
pub struct ThreadCpuTime {
    pub wall: WallTime,
}

fn thread_cpu_ns() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid out-pointer; the clock id is a constant supported on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = f64;
    type Value = f64;
    fn start(&self) -> f64 {
        thread_cpu_ns()
    }
    fn end(&self, i: f64) -> f64 {
        thread_cpu_ns() - i
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, v: &f64) -> f64 {
        *v
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.wall.formatter()
    }
}

/// A criterion group `$name` running `$target` in thread CPU time ([`ThreadCpuTime`]).
#[allow(unused_macros)]
macro_rules! cpu_group {
    ($name:ident, $target:ident) => {
        criterion::criterion_group! {
            name = $name;
            config = criterion::Criterion::default()
                .with_measurement(common::ThreadCpuTime {
                    wall: criterion::measurement::WallTime,
                });
            targets = $target
        }
    };
}
#[allow(unused_imports)]
pub(crate) use cpu_group;
