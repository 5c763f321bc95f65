//! Running the lockstep experiment on one CPU.
//!
//! In lockstep the two nodes hand each control period back and forth: the
//! simulator's frame goes to its DDS thread, over loopback to the brain's
//! DDS thread, to the brain's task, and the command comes back the same
//! way. The chain is serial, so a second core adds no throughput; what it
//! adds is cross-core wake-ups, and on a virtual machine each of those is
//! an inter-processor interrupt through the hypervisor that costs more
//! than a period's computation (`cargo bench -p snn-nav-launcher --bench
//! realtime_factor` measures pinned against spread; the figures are in
//! the README's benchmark table).
//!
//! The pinned threads also run under `SCHED_BATCH`: the woken thread of a
//! hand-off then waits for the waker to block instead of preempting it,
//! so a node publishes its whole period (seven samples from the
//! simulator) before its DDS thread sends them, instead of switching back
//! and forth per sample. It needs no privilege and changes nothing else
//! (same nice level, same CPU share).
//!
//! A thread inherits the affinity and the policy of the thread that
//! creates it, so [`pin_to_one_cpu`] is called before the runtime and the
//! DDS participants (and their threads) exist; dropping the guard gives
//! the calling thread its previous CPUs and policy back (threads created in
//! between keep the one CPU and the batch policy).

use std::io;

/// Restores the calling thread's previous CPU set and scheduling policy
/// when dropped.
#[derive(Debug)]
pub struct Pinned {
    #[cfg(target_os = "linux")]
    previous: nix::sched::CpuSet,
    /// The calling thread's scheduling policy before (`None`: unchanged).
    #[cfg(target_os = "linux")]
    policy: Option<libc::c_int>,
    /// The CPU the thread was pinned to (`None`: left as it was).
    cpu: Option<usize>,
}

impl Pinned {
    /// The CPU the thread was pinned to, or `None` where pinning is not
    /// supported (then nothing changed).
    pub fn cpu(&self) -> Option<usize> {
        self.cpu
    }
}

/// Pins the calling thread (and every thread it creates from now on) to
/// one CPU of its current set: the one it is running on, so that
/// concurrent runs spread over the machine as the scheduler placed them;
/// and puts it under `SCHED_BATCH` where the kernel allows (see the module
/// documentation). A no-op outside Linux.
#[cfg(target_os = "linux")]
pub fn pin_to_one_cpu() -> io::Result<Pinned> {
    use nix::sched::{CpuSet, sched_getaffinity, sched_getcpu, sched_setaffinity};
    use nix::unistd::Pid;
    let me = Pid::from_raw(0);
    let previous = sched_getaffinity(me).map_err(io::Error::from)?;
    let allowed = |c: usize| previous.is_set(c).unwrap_or(false);
    let cpu = match sched_getcpu() {
        Ok(c) if allowed(c) => c,
        _ => (0..CpuSet::count())
            .find(|&c| allowed(c))
            .ok_or_else(|| io::Error::other("the thread's CPU set is empty"))?,
    };
    let mut one = CpuSet::new();
    one.set(cpu).map_err(io::Error::from)?;
    sched_setaffinity(me, &one).map_err(io::Error::from)?;
    Ok(Pinned {
        previous,
        policy: set_policy(libc::SCHED_BATCH),
        cpu: Some(cpu),
    })
}

/// Sets the calling thread's scheduling policy (priority 0) and returns
/// the previous one; `None` (nothing changed) where it fails: the policy is
/// a speed-up, not a requirement.
#[cfg(target_os = "linux")]
fn set_policy(policy: libc::c_int) -> Option<libc::c_int> {
    // SAFETY: plain system calls on the calling thread (pid 0), with a
    // parameter struct that lives across the call.
    let previous = unsafe { libc::sched_getscheduler(0) };
    if previous < 0 {
        return None;
    }
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: as above.
    let done = unsafe { libc::sched_setscheduler(0, policy, &param) };
    (done == 0).then_some(previous)
}

/// The calling thread's scheduling policy.
#[cfg(all(test, target_os = "linux"))]
fn policy() -> libc::c_int {
    // SAFETY: a plain system call on the calling thread.
    unsafe { libc::sched_getscheduler(0) }
}

/// Pins the calling thread to one CPU (a no-op outside Linux).
#[cfg(not(target_os = "linux"))]
pub fn pin_to_one_cpu() -> io::Result<Pinned> {
    Ok(Pinned { cpu: None })
}

/// Moves the calling thread off the CPU it is pinned to, onto every other
/// online CPU: for a thread created inside the pinned region that works
/// on its own (the recording's writer), so that its work does not take
/// the lockstep's CPU. Best effort and a no-op on a one-CPU machine or
/// outside Linux; it never wakes the lockstep (no message is waited on).
pub fn off_the_pinned_cpu() {
    #[cfg(target_os = "linux")]
    {
        use nix::sched::{CpuSet, sched_getaffinity, sched_setaffinity};
        use nix::unistd::Pid;
        let me = Pid::from_raw(0);
        let Ok(now) = sched_getaffinity(me) else {
            return;
        };
        let mut others = CpuSet::new();
        for c in 0..CpuSet::count() {
            if !now.is_set(c).unwrap_or(true) {
                let _ = others.set(c);
            }
        }
        // The kernel keeps only the CPUs the process may use; a set with
        // none of them (a one-CPU machine) is refused and the thread stays.
        let _ = sched_setaffinity(me, &others);
    }
}

#[cfg(target_os = "linux")]
impl Drop for Pinned {
    fn drop(&mut self) {
        // Best effort: failing to widen again only costs speed.
        let _ = nix::sched::sched_setaffinity(nix::unistd::Pid::from_raw(0), &self.previous);
        if let Some(p) = self.policy {
            set_policy(p);
        }
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;
    use nix::sched::{CpuSet, sched_getaffinity};
    use nix::unistd::Pid;

    fn cpus() -> Vec<usize> {
        let set = sched_getaffinity(Pid::from_raw(0)).unwrap();
        (0..CpuSet::count())
            .filter(|&c| set.is_set(c).unwrap())
            .collect()
    }

    #[test]
    fn pins_new_threads_to_one_cpu_in_batch_and_restores_the_caller() {
        // Affinity is per thread: a thread of its own leaves the test
        // harness's threads alone.
        std::thread::spawn(|| {
            let before = cpus();
            let before_policy = policy();
            let pinned = pin_to_one_cpu().unwrap();
            let cpu = pinned.cpu().unwrap();
            assert!(before.contains(&cpu));
            assert_eq!(cpus(), vec![cpu]);
            let child = std::thread::spawn(cpus).join().unwrap();
            assert_eq!(child, vec![cpu], "a new thread inherits the one CPU");
            assert_eq!(policy(), libc::SCHED_BATCH);
            let child = std::thread::spawn(policy).join().unwrap();
            assert_eq!(child, libc::SCHED_BATCH, "a new thread inherits the policy");
            drop(pinned);
            assert_eq!(cpus(), before);
            assert_eq!(policy(), before_policy);
        })
        .join()
        .unwrap();
    }
}
