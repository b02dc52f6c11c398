//! MCAP logging: JSON-encoded channels with JSON-Schema schemas, readable by Foxglove and by
//! the Python `mcap` package.
//!
//! Topics (names are stable; see [`topics`] and [`foxglove`]): `/scene/elements`,
//! `/joint_states` (one per robot, suffixed `/arm<k>` when there are several), `/ee/pose`,
//! `/ee/target`, `/object/pose` (`foxglove.PoseInFrame` with our flat columns),
//! `/wrench/ideal_contact` (the laws' wrist input), `/wrench/flange` (the measuring F/T
//! sensor), `/wrench/contact`, `/contact/colliders`, `/base/state`, `/controller/<name>`,
//! `/diagnostics`, and for Foxglove's 3D panel `/tf` (`foxglove.FrameTransforms`: world →
//! base → links → fixed frames, and the scene's elements), `/scene/robot`,
//! `/scene/environment` and `/scene/forces` (`foxglove.SceneUpdate`: collision geometry,
//! walls and objects, contact-force arrows). Which instant each samples (before or after the
//! period's physics step) and its log time: the table in `docs/logs.md`. In short,
//! `/ee/target` and `/controller/<name>` carry the observation time they were computed from,
//! the state the time after the step. A log may also feed a live view
//! ([`McapLog::with_live`], [`McapLog::live_only`]; see [`crate::live`]), and record only some
//! topics ([`McapLog::with_topics`], [`TopicFilter`]).
//!
//! The file is chunked (uncompressed, 1 MiB chunks), written to a temporary file beside its
//! path and renamed onto it when finalised, on every exit path: explicitly by
//! [`McapLog::finish`], and by `Drop` on errors, panics and Ctrl-C (the runner stops the loop
//! and returns). A killed run leaves `<name>.partial-<pid>-<n>`; [`read_log`] recovers every
//! complete chunk of it and says how much it recovered.

mod filter;
pub mod foxglove;
pub(crate) mod record;
pub mod topics;
pub(crate) mod viz;
mod writer;

pub use filter::{TopicFilter, TOPICS};
pub use writer::{
    check_replaceable, read_log, read_messages, replace_file, LogContents, LoggedMessage, McapLog,
};
