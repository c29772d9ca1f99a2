//! One writer per run folder: before a process touches a run folder it claims it, by
//! creating `claim.json` in it atomically (a hard link of a complete temporary file, which
//! fails when the name exists, on local disks and on NFS alike, where `flock` may not
//! reach across nodes). The claim names its holder (host, pid, start) and carries a
//! heartbeat that a thread of the holding process renews every [`HEARTBEAT_INTERVAL`]
//! while the run is worked on; it is removed when the run ends. A claim the thread
//! cannot renew (the write fails, or the claim is no longer this process's) is marked
//! troubled, and its run stops at its next evaluation ([`Claim::trouble`]): a writer
//! whose heartbeat silently stopped would look stale after [`STALE_AFTER`] and be taken
//! over while it still writes.
//!
//! A claim held by someone else is *live* unless it is stale: its holder is a process of
//! this host that no longer exists (or has this process's pid without being one of its
//! claims), or its heartbeat is older than [`STALE_AFTER`] (a holder on another node that
//! died with it). A heartbeat from the future (more than [`HEARTBEAT_INTERVAL`] ahead of
//! this clock: a node whose clock is wrong, or a hand-made file) says nothing about the
//! holder's age, so such a claim is judged by this process's own clock instead: it is
//! stale once this process has seen it unchanged for [`STALE_AFTER`]. A stale claim is
//! taken over: renamed away atomically (so of two takers exactly one gets it), then
//! claimed anew. A live claim is never touched and neither is its folder.
//!
//! This module decides who may write a folder; what is written there is the run's
//! business, and which runs there are the plan's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::provenance::{host_name, process_alive, rfc3339, unix_time_s};

/// The claim's name inside a run folder.
pub(crate) const CLAIM_FILE: &str = "claim.json";
/// How often a holder renews its claims' heartbeats.
pub(crate) const HEARTBEAT_INTERVAL: Duration = Duration::from_secs(30);
/// A heartbeat older than this means the holder is gone (20 missed beats: generous for
/// clock skew between nodes and for a file system that stalls).
pub(crate) const STALE_AFTER: Duration = Duration::from_secs(600);

/// Who holds a run folder: `claim.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    pub host: String,
    pub pid: u32,
    /// RFC 3339 UTC, for people.
    pub started: String,
    /// Seconds since the Unix epoch of the last renewal.
    pub heartbeat_unix_s: u64,
    /// Tells this holder's claims from an earlier process of the same host and pid.
    pub token: String,
}

impl Holder {
    fn new(token: String) -> Holder {
        Holder {
            host: host_name(),
            pid: std::process::id(),
            started: rfc3339(std::time::SystemTime::now()),
            heartbeat_unix_s: unix_time_s(),
            token,
        }
    }

    /// `host pid N since T, heartbeat S s ago`, for one-line messages.
    pub(crate) fn describe(&self) -> String {
        let now = unix_time_s();
        let beat = if self.heartbeat_unix_s > now {
            format!("heartbeat {} s in the future", self.heartbeat_unix_s - now)
        } else {
            format!("heartbeat {} s ago", now - self.heartbeat_unix_s)
        };
        format!(
            "{} pid {} since {}, {beat}",
            self.host, self.pid, self.started
        )
    }

    /// Whether the heartbeat lies further ahead of `now_s` than a renewal could put it:
    /// its age cannot be told from it (see the module documentation).
    pub(crate) fn is_from_the_future(&self, now_s: u64) -> bool {
        self.heartbeat_unix_s > now_s + HEARTBEAT_INTERVAL.as_secs()
    }

    /// Whether this claim no longer protects anything (see the module documentation).
    /// `alive` answers for pids of this host; `now_s` is the current Unix time.
    pub(crate) fn is_stale(
        &self,
        this_host: &str,
        now_s: u64,
        alive: impl Fn(u32) -> bool,
    ) -> bool {
        if self.host == this_host && (self.pid == std::process::id() || !alive(self.pid)) {
            return true;
        }
        now_s.saturating_sub(self.heartbeat_unix_s) > STALE_AFTER.as_secs()
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ClaimError {
    #[error("{} is being made by another process ({})", dir.display(), holder.describe())]
    Held { dir: PathBuf, holder: Holder },
    #[error(
        "{} was taken over by another process while this one ran ({holder}); its files may be mixed: redo it",
        dir.display()
    )]
    Lost { dir: PathBuf, holder: String },
    #[error(
        "cannot renew the claim of {} ({reason}); the run was stopped so that no other process takes it over while this one writes: redo it",
        dir.display()
    )]
    Unrenewed { dir: PathBuf, reason: String },
    #[error(
        "{} is {what}, not a plain folder: refused (a run folder is never written or cleared through a link; move it away or replace it with a folder)",
        dir.display()
    )]
    NotAPlainFolder { dir: PathBuf, what: &'static str },
    #[error("cannot claim {}: {source}", dir.display())]
    Io {
        dir: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// One claim of this process as the heartbeat thread sees it.
struct Held {
    holder: Holder,
    /// Why the claim could not be renewed; once set, it stays and the claim is no longer
    /// renewed.
    trouble: Option<Trouble>,
}

#[derive(Debug, Clone)]
enum Trouble {
    /// Another holder's claim is in the folder: the description of that holder.
    Lost(String),
    /// The renewal failed: why.
    Unrenewed(String),
}

/// How a claim's heartbeat is written (a seam for tests that make renewals fail).
type Renew = fn(&Path, &Holder) -> std::io::Result<()>;

/// The claims of this process, with the thread that renews their heartbeats. Dropping it
/// stops the thread.
pub(crate) struct Claims {
    held: Arc<Mutex<BTreeMap<PathBuf, Held>>>,
    /// Claims with a heartbeat from the future, as this process first saw them unchanged:
    /// (token, heartbeat) and when.
    sightings: Mutex<BTreeMap<PathBuf, (String, u64, Instant)>>,
    /// How long such a claim must stay unchanged to be stale ([`STALE_AFTER`]).
    unchanged_for: Duration,
    stop: Option<mpsc::Sender<()>>,
    beat: Option<std::thread::JoinHandle<()>>,
}

impl Claims {
    /// No claims yet; the heartbeat thread starts. Without it no claim could be kept, so
    /// failing to start it is an error, not a silent absence of heartbeats.
    pub fn start() -> std::io::Result<Claims> {
        Self::with(HEARTBEAT_INTERVAL, write_holder)
    }

    pub(crate) fn with(interval: Duration, renew: Renew) -> std::io::Result<Claims> {
        Self::with_unchanged_for(interval, renew, STALE_AFTER)
    }

    fn with_unchanged_for(
        interval: Duration,
        renew: Renew,
        unchanged_for: Duration,
    ) -> std::io::Result<Claims> {
        let held: Arc<Mutex<BTreeMap<PathBuf, Held>>> = Arc::default();
        let (stop, stopped) = mpsc::channel::<()>();
        let beating = Arc::clone(&held);
        let beat = std::thread::Builder::new()
            .name("gaitmap-heartbeat".into())
            .spawn(move || {
                while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(interval) {
                    let mut held = beating
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner);
                    for (dir, claim) in held.iter_mut() {
                        if claim.trouble.is_none() {
                            claim.trouble = renew_one(dir, &mut claim.holder, renew).err();
                        }
                    }
                }
            })?;
        Ok(Claims {
            held,
            sightings: Mutex::default(),
            unchanged_for,
            stop: Some(stop),
            beat: Some(beat),
        })
    }

    /// Claims `dir` (created if needed) for this process, taking over a stale claim.
    pub(crate) fn acquire(&self, dir: &Path) -> Result<Claim<'_>, ClaimError> {
        let io = |source| ClaimError::Io {
            dir: dir.to_path_buf(),
            source,
        };
        check_plain_folder(dir)?;
        std::fs::create_dir_all(dir).map_err(io)?;
        let path = dir.join(CLAIM_FILE);
        let me = Holder::new(new_token());
        // Registered before the claim is made (making it takes the registry's lock
        // itself), so an interruption removes it if and only if it is this one.
        let (dir_owned, token) = (dir.to_path_buf(), me.token.clone());
        let interrupt = crate::interrupt::register(move || {
            if read_holder(&dir_owned).is_some_and(|h| h.token == token) {
                let _ = std::fs::remove_file(dir_owned.join(CLAIM_FILE));
            }
        });
        // Each turn either claims, finds a live holder, or removes one stale claim; a
        // few turns settle any race between takers.
        for _ in 0..4 {
            match crate::fsutil::create_new_atomically(&path, holder_json(&me).as_bytes()) {
                Ok(()) => {
                    let held = Held {
                        holder: me.clone(),
                        trouble: None,
                    };
                    self.lock().insert(dir.to_path_buf(), held);
                    return Ok(Claim {
                        claims: self,
                        dir: dir.to_path_buf(),
                        token: me.token,
                        _interrupt: interrupt,
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(io(e)),
            }
            let Some(holder) = read_holder(dir) else {
                // Unreadable: being written by a holder without hard links, or damaged.
                // Only its age can tell.
                if file_age(&path).is_some_and(|age| age > STALE_AFTER) {
                    take_over(dir, None).map_err(io)?;
                    continue;
                }
                return Err(ClaimError::Held {
                    dir: dir.to_path_buf(),
                    holder: Holder {
                        host: "unknown (claim.json unreadable)".into(),
                        pid: 0,
                        started: "?".into(),
                        heartbeat_unix_s: unix_time_s(),
                        token: String::new(),
                    },
                });
            };
            // Our own pid in a claim is a leftover of an earlier process, unless it is
            // one of this process's claims (another worker of ours holds the run).
            let ours = self
                .lock()
                .get(dir)
                .is_some_and(|h| h.holder.token == holder.token);
            if ours
                || !(holder.is_stale(&me.host, unix_time_s(), process_alive)
                    || self.unchanged_from_the_future(dir, &holder))
            {
                return Err(ClaimError::Held {
                    dir: dir.to_path_buf(),
                    holder,
                });
            }
            take_over(dir, Some(&holder.token)).map_err(io)?;
        }
        Err(io(std::io::Error::other(
            "other processes keep claiming it; try again",
        )))
    }

    /// For a claim whose heartbeat is from the future: whether this process has seen it
    /// unchanged for the stale interval (by this process's clock). Records a first
    /// sighting, and forgets claims that changed or are no longer from the future.
    fn unchanged_from_the_future(&self, dir: &Path, holder: &Holder) -> bool {
        let mut sightings = self
            .sightings
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if !holder.is_from_the_future(unix_time_s()) {
            sightings.remove(dir);
            return false;
        }
        let now = Instant::now();
        let seen = sightings
            .entry(dir.to_path_buf())
            .or_insert_with(|| (holder.token.clone(), holder.heartbeat_unix_s, now));
        if seen.0 != holder.token || seen.1 != holder.heartbeat_unix_s {
            *seen = (holder.token.clone(), holder.heartbeat_unix_s, now);
        }
        now.duration_since(seen.2) > self.unchanged_for
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<PathBuf, Held>> {
        self.held
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl Drop for Claims {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(beat) = self.beat.take() {
            let _ = beat.join();
        }
    }
}

/// A held claim; dropping it releases the folder (removes `claim.json` if it is still
/// this claim's).
pub(crate) struct Claim<'a> {
    claims: &'a Claims,
    dir: PathBuf,
    token: String,
    /// Removes `claim.json` if the process is interrupted while it holds the claim.
    _interrupt: crate::interrupt::Registered,
}

impl Claim<'_> {
    /// Whether someone else has taken this claim over (this process stalled for longer
    /// than [`STALE_AFTER`]): then the folder's files may be theirs.
    pub(crate) fn is_lost(&self) -> bool {
        read_holder(&self.dir).is_none_or(|h| h.token != self.token)
    }

    /// What the heartbeat thread found at its last renewal: an error when the claim
    /// could not be renewed or is no longer this process's. Cheap (no file is read), for
    /// a run to ask after every evaluation and stop writing.
    pub(crate) fn trouble(&self) -> Result<(), ClaimError> {
        let trouble = self
            .claims
            .lock()
            .get(&self.dir)
            .and_then(|h| h.trouble.clone());
        match trouble {
            None => Ok(()),
            Some(Trouble::Lost(holder)) => Err(ClaimError::Lost {
                dir: self.dir.clone(),
                holder,
            }),
            Some(Trouble::Unrenewed(reason)) => Err(ClaimError::Unrenewed {
                dir: self.dir.clone(),
                reason,
            }),
        }
    }

    /// [`Claim::trouble`], and whether the claim on disk is still this one: what a run
    /// asks before it counts as made.
    pub(crate) fn verify(&self) -> Result<(), ClaimError> {
        self.trouble()?;
        if self.is_lost() {
            return Err(ClaimError::Lost {
                dir: self.dir.clone(),
                holder: read_holder(&self.dir).map_or_else(|| "unknown".into(), |h| h.describe()),
            });
        }
        Ok(())
    }

    /// Removes everything in the folder except the claim and a run's checkpoint (which
    /// the run takes up if it is its own, [`crate::run::checkpoint`]): what an earlier,
    /// interrupted writer left (partial logs, temporary files).
    pub(crate) fn clear_folder(&self) -> std::io::Result<()> {
        use crate::run::checkpoint;
        for entry in std::fs::read_dir(&self.dir)? {
            let entry = entry?;
            let name = entry.file_name();
            if name == CLAIM_FILE || name == checkpoint::FILE || name == checkpoint::PROGRESS {
                continue;
            }
            if entry.file_type()?.is_dir() {
                std::fs::remove_dir_all(entry.path())?;
            } else {
                std::fs::remove_file(entry.path())?;
            }
        }
        Ok(())
    }
}

impl Drop for Claim<'_> {
    fn drop(&mut self) {
        self.claims.lock().remove(&self.dir);
        if !self.is_lost() {
            let _ = std::fs::remove_file(self.dir.join(CLAIM_FILE));
        }
    }
}

/// `dir` is a plain folder or does not exist yet: a symbolic link (to a folder or not),
/// a file, a device, a FIFO or a socket is refused, so that clearing a run folder never
/// deletes anything outside the sweep.
pub(super) fn check_plain_folder(dir: &Path) -> Result<(), ClaimError> {
    let Ok(meta) = std::fs::symlink_metadata(dir) else {
        return Ok(());
    };
    if meta.file_type().is_dir() {
        return Ok(());
    }
    Err(ClaimError::NotAPlainFolder {
        dir: dir.to_path_buf(),
        what: crate::fsutil::file_kind(meta.file_type()),
    })
}

fn new_token() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!(
        "{}-{nanos:x}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

fn holder_json(holder: &Holder) -> String {
    format!(
        "{}\n",
        serde_json::to_string_pretty(holder).expect("a holder serialises")
    )
}

/// Renews one claim of this process: only while it is still ours (a claim taken over is
/// the new holder's to renew), and any failure is the claim's trouble.
fn renew_one(dir: &Path, holder: &mut Holder, renew: Renew) -> Result<(), Trouble> {
    match read_holder(dir) {
        Some(h) if h.token == holder.token => {}
        Some(other) => return Err(Trouble::Lost(other.describe())),
        None => {
            return Err(Trouble::Unrenewed(format!(
                "{CLAIM_FILE} is missing or unreadable"
            )));
        }
    }
    holder.heartbeat_unix_s = unix_time_s();
    renew(&dir.join(CLAIM_FILE), holder).map_err(|e| Trouble::Unrenewed(e.to_string()))
}

fn write_holder(path: &Path, holder: &Holder) -> std::io::Result<()> {
    crate::fsutil::write_atomically(path, holder_json(holder).as_bytes())
}

/// The holder `dir/claim.json` records; None when there is none or it does not read.
pub(crate) fn read_holder(dir: &Path) -> Option<Holder> {
    let text = crate::fsutil::read_text_bounded(
        &dir.join(CLAIM_FILE),
        crate::fsutil::limits::CLAIM,
        false,
    )
    .ok()?;
    serde_json::from_str(&text).ok()
}

fn file_age(path: &Path) -> Option<Duration> {
    std::fs::metadata(path)
        .ok()?
        .modified()
        .ok()?
        .elapsed()
        .ok()
}

/// Moves the stale claim (with token `stale`, or unreadable: `None`) out of the way. The
/// rename is atomic: of several takers one moves it. If what was moved is not the claim
/// judged stale (another taker already replaced it by a fresh one), it is put back.
fn take_over(dir: &Path, stale: Option<&str>) -> std::io::Result<()> {
    let path = dir.join(CLAIM_FILE);
    let aside = dir.join(format!(".claim.json.stale-{}", new_token()));
    match std::fs::rename(&path, &aside) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e),
    }
    let moved = std::fs::read_to_string(&aside)
        .ok()
        .and_then(|t| serde_json::from_str::<Holder>(&t).ok());
    let same = match (stale, &moved) {
        (Some(token), Some(h)) => h.token == token,
        (None, None) => true,
        _ => false,
    };
    if !same {
        // Back under its name unless yet another claim is there now.
        let _ = std::fs::hard_link(&aside, &path);
    }
    std::fs::remove_file(&aside)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn holder(host: &str, pid: u32, heartbeat_unix_s: u64) -> Holder {
        Holder {
            host: host.into(),
            pid,
            started: "2024-01-01T00:00:00Z".into(),
            heartbeat_unix_s,
            token: "t".into(),
        }
    }

    #[test]
    fn staleness_follows_the_documented_rule() {
        let now = 1_000_000;
        let alive = |pid: u32| pid == 42;
        // This host: a live pid holds, a dead one does not; our own pid is a leftover.
        assert!(!holder("me", 42, now).is_stale("me", now, alive));
        assert!(holder("me", 43, now).is_stale("me", now, alive));
        assert!(holder("me", std::process::id(), now).is_stale("me", now, |_| true));
        // Another host: only the heartbeat tells.
        let fresh = now - STALE_AFTER.as_secs();
        assert!(!holder("other", 43, fresh).is_stale("me", now, alive));
        assert!(holder("other", 43, fresh - 1).is_stale("me", now, alive));
        // A live pid on this host with an old heartbeat (a hung process) is stale too.
        assert!(holder("me", 42, fresh - 1).is_stale("me", now, alive));
    }

    #[test]
    fn a_claim_is_exclusive_and_released_on_drop() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let claims = Claims::start().unwrap();
        let claim = claims.acquire(&dir).unwrap();
        let on_disk = read_holder(&dir).unwrap();
        assert_eq!(
            (on_disk.host.as_str(), on_disk.pid),
            (host_name().as_str(), std::process::id())
        );
        assert!(!claim.is_lost());
        // The same process again (another worker): a live claim it holds.
        let err = claims.acquire(&dir).err().expect("held");
        assert!(matches!(err, ClaimError::Held { .. }), "{err}");
        assert!(err.to_string().contains("being made by another process"));
        drop(claim);
        assert!(!dir.join(CLAIM_FILE).exists());
        drop(claims.acquire(&dir).unwrap());
        // No temporary files are left beside it.
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert!(names.is_empty(), "{names:?}");
    }

    #[test]
    fn a_live_claim_of_another_process_is_refused_and_left_alone() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        std::fs::create_dir_all(&dir).unwrap();
        // pid 1 exists on every Linux machine and is never us.
        let other = Holder {
            pid: 1,
            ..Holder::new("theirs".into())
        };
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&other)).unwrap();
        std::fs::write(dir.join("progress.csv"), "theirs").unwrap();
        let claims = Claims::start().unwrap();
        let err = claims.acquire(&dir).err().expect("held");
        let msg = err.to_string();
        assert!(
            msg.contains(&format!("{} pid 1 since", host_name())),
            "{msg}"
        );
        assert_eq!(read_holder(&dir).unwrap(), other);
        assert_eq!(
            std::fs::read_to_string(dir.join("progress.csv")).unwrap(),
            "theirs"
        );
    }

    #[test]
    fn stale_claims_are_taken_over() {
        let tmp = tempfile::tempdir().unwrap();
        let claims = Claims::start().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let cases = [
            Holder {
                pid: dead,
                ..Holder::new("dead pid".into())
            },
            Holder {
                host: "another-node".into(),
                heartbeat_unix_s: unix_time_s() - STALE_AFTER.as_secs() - 5,
                ..Holder::new("silent node".into())
            },
        ];
        for (i, stale) in cases.iter().enumerate() {
            let dir = tmp.path().join(format!("run{i}"));
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join(CLAIM_FILE), holder_json(stale)).unwrap();
            let claim = claims.acquire(&dir).unwrap();
            let now = read_holder(&dir).unwrap();
            assert_eq!(now.pid, std::process::id(), "{}", stale.token);
            assert_ne!(now.token, stale.token);
            drop(claim);
        }
        // A live claim on another node with a fresh heartbeat is not.
        let dir = tmp.path().join("live");
        std::fs::create_dir_all(&dir).unwrap();
        let live = Holder {
            host: "another-node".into(),
            ..Holder::new("live".into())
        };
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&live)).unwrap();
        assert!(claims.acquire(&dir).is_err());
        assert_eq!(read_holder(&dir).unwrap(), live);
    }

    #[test]
    fn a_claim_from_the_future_is_taken_over_once_seen_unchanged_long_enough() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        std::fs::create_dir_all(&dir).unwrap();
        let year = 365 * 24 * 3600;
        let future = |token: &str, heartbeat_unix_s| Holder {
            host: "another-node".into(),
            heartbeat_unix_s,
            ..Holder::new(token.into())
        };
        let claims = Claims::with_unchanged_for(
            HEARTBEAT_INTERVAL,
            write_holder,
            Duration::from_millis(200),
        )
        .unwrap();
        let stuck = future("stuck", unix_time_s() + year);
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&stuck)).unwrap();
        // First seen: held, and described as it is.
        let err = claims.acquire(&dir).err().expect("held when first seen");
        assert!(err.to_string().contains("s in the future"), "{err}");
        // A holder that renews (its heartbeat changes) stays live however far ahead.
        std::thread::sleep(Duration::from_millis(300));
        let renewing = Holder {
            heartbeat_unix_s: stuck.heartbeat_unix_s + 30,
            ..stuck.clone()
        };
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&renewing)).unwrap();
        assert!(
            claims.acquire(&dir).is_err(),
            "a changed claim is seen anew"
        );
        // Unchanged for longer than the interval: taken over.
        std::thread::sleep(Duration::from_millis(300));
        let claim = claims.acquire(&dir).expect("taken over");
        assert_eq!(read_holder(&dir).unwrap().pid, std::process::id());
        drop(claim);
        // With the real interval (STALE_AFTER) the same claim is not taken at once.
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&stuck)).unwrap();
        let patient = Claims::start().unwrap();
        assert!(patient.acquire(&dir).is_err());
        std::thread::sleep(Duration::from_millis(300));
        assert!(patient.acquire(&dir).is_err());
        assert_eq!(read_holder(&dir).unwrap(), stuck);
    }

    #[test]
    fn the_heartbeat_renews_a_held_claim() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let claims = Claims::with(Duration::from_millis(1), write_holder).unwrap();
        let _claim = claims.acquire(&dir).unwrap();
        // Age the claim on disk; the heartbeat thread brings it back to now (waits on
        // the outcome, not on a time).
        let mut old = read_holder(&dir).unwrap();
        old.heartbeat_unix_s = 5;
        let aged = dir.join("aged");
        std::fs::write(&aged, holder_json(&old)).unwrap();
        std::fs::rename(&aged, dir.join(CLAIM_FILE)).unwrap();
        while read_holder(&dir).is_none_or(|h| h.heartbeat_unix_s == 5) {
            std::thread::yield_now();
        }
    }

    /// Waits (on the outcome, with a generous bound against a hang) until `claim`
    /// reports trouble.
    fn trouble_of(claim: &Claim) -> ClaimError {
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        loop {
            if let Err(e) = claim.trouble() {
                return e;
            }
            assert!(std::time::Instant::now() < deadline, "no trouble reported");
            std::thread::yield_now();
        }
    }

    #[test]
    fn a_claim_whose_renewals_fail_reports_it() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let failing: Renew = |_, _| Err(std::io::Error::other("disk quota exceeded"));
        let claims = Claims::with(Duration::from_millis(1), failing).unwrap();
        let claim = claims.acquire(&dir).unwrap();
        let err = trouble_of(&claim);
        assert!(matches!(err, ClaimError::Unrenewed { .. }), "{err}");
        let msg = err.to_string();
        assert!(msg.contains("cannot renew the claim of"), "{msg}");
        assert!(msg.contains("disk quota exceeded"), "{msg}");
        assert!(claim.verify().is_err());
        // The claim on disk is still ours, so dropping it releases the folder.
        drop(claim);
        assert!(!dir.join(CLAIM_FILE).exists());
    }

    #[test]
    fn a_claim_taken_over_while_held_is_reported_by_the_heartbeat() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let claims = Claims::with(Duration::from_millis(1), write_holder).unwrap();
        let claim = claims.acquire(&dir).unwrap();
        assert!(claim.trouble().is_ok());
        let theirs = Holder {
            host: "another-node".into(),
            ..Holder::new("theirs".into())
        };
        // Replaced whole, as a taker in another process does: under a temporary name of
        // its own (write_holder's is this process's, which the heartbeat thread uses at the
        // same moment), then renamed over the claim.
        // A renewal that read the claim just before the rename writes ours back over
        // theirs (renew_one checks, then writes): in this process's 1 ms beat that
        // happens now and then, and a real taker's own heartbeat would then find itself
        // replaced. So the takeover is repeated until it stays in place.
        let ours = read_holder(&dir).unwrap().token;
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        let err = 'taken: loop {
            let taker_tmp = dir.join(".claim.json.taker");
            std::fs::write(&taker_tmp, holder_json(&theirs)).unwrap();
            std::fs::rename(&taker_tmp, dir.join(CLAIM_FILE)).unwrap();
            loop {
                if let Err(e) = claim.trouble() {
                    break 'taken e;
                }
                if read_holder(&dir).is_some_and(|h| h.token == ours) {
                    break; // the race above: take it over again
                }
                assert!(std::time::Instant::now() < deadline, "no trouble reported");
                std::thread::yield_now();
            }
        };
        assert!(matches!(err, ClaimError::Lost { .. }), "{err}");
        assert!(err.to_string().contains("another-node pid"), "{err}");
        // Not renewed (it is theirs now), and left to them.
        drop(claim);
        assert_eq!(read_holder(&dir).unwrap(), theirs);
    }

    #[test]
    fn a_claim_taken_over_is_noticed_and_not_released() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let claims = Claims::start().unwrap(); // no beat during the test
        let claim = claims.acquire(&dir).unwrap();
        let theirs = Holder {
            host: "another-node".into(),
            ..Holder::new("theirs".into())
        };
        std::fs::write(dir.join(CLAIM_FILE), holder_json(&theirs)).unwrap();
        assert!(claim.is_lost());
        drop(claim);
        assert_eq!(read_holder(&dir).unwrap(), theirs);
    }
}
