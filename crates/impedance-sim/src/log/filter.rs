//! Which topics a log records (`impedance run --topics`, [`crate::RunOptions::topics`]): the
//! named topics and the topics below them (`/ee/pose` also records `/ee/pose/arm1`,
//! `/controller` every controller's topic), and always `/diagnostics` (one message: how the
//! run ended, a divergence included). A topic left out is never encoded, so a run that records
//! a few topics writes and costs a fraction of a full log; what it simulates is the same.

use crate::error::{config, Result};

/// Every topic the runner writes, each with the topics below it (`/arm<k>` suffixes, the
/// controller's name); the table of `docs/logs.md`.
pub const TOPICS: [&str; 17] = [
    "/scene/elements",
    "/scene/robot",
    "/scene/environment",
    "/scene/forces",
    "/tf",
    "/joint_states",
    "/ee/pose",
    "/ee/target",
    "/object/pose",
    "/wrench/ideal_contact",
    "/wrench/ideal_contact_true",
    "/wrench/flange",
    "/wrench/contact",
    "/contact/colliders",
    "/base/state",
    "/controller",
    "/diagnostics",
];

/// `topic` is `name` or below it (`/a/b` is below `/a`, `/ab` is not).
fn within(topic: &str, name: &str) -> bool {
    topic
        .strip_prefix(name)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('/'))
}

/// The topics a log records: the names given and everything below each.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicFilter {
    names: Vec<String>,
}

impl TopicFilter {
    /// A filter recording `names` and the topics below them.
    ///
    /// # Errors
    /// [`crate::SimError::InvalidConfig`] for an empty list, and for a name that is not a
    /// topic the runner writes, nor below one, nor above one (a misspelt name would
    /// otherwise record nothing and say nothing).
    pub fn new<S: AsRef<str>>(names: &[S]) -> Result<Self> {
        if names.is_empty() {
            return Err(config(
                "the topic list is empty (leave it out to record every topic)",
            ));
        }
        let mut kept = Vec::with_capacity(names.len());
        for name in names {
            let name = name.as_ref();
            let known = TOPICS.iter().any(|t| within(name, t) || within(t, name));
            let well_formed = name.len() > 1
                && name.starts_with('/')
                && !name.ends_with('/')
                && !name.contains("//")
                && !name.contains(char::is_whitespace);
            if !(known && well_formed) {
                return Err(config(format!(
                    "`{name}` is not a topic of the log; topics (each with those below it): {}",
                    TOPICS.join(", ")
                )));
            }
            kept.push(name.to_string());
        }
        Ok(TopicFilter { names: kept })
    }

    /// Parse a comma-separated list (`/ee/pose,/wrench/contact`), as [`new`](Self::new).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn parse(list: &str) -> Result<Self> {
        let names: Vec<&str> = list.split(',').map(str::trim).collect();
        if names.iter().any(|n| n.is_empty()) {
            return Err(config(format!(
                "`{list}`: an empty topic name in the list (names are separated by commas)"
            )));
        }
        Self::new(&names)
    }

    /// Whether `topic` is recorded (`/diagnostics` always is).
    #[must_use]
    pub fn wants(&self, topic: &str) -> bool {
        topic == "/diagnostics" || self.names.iter().any(|n| within(topic, n))
    }

    /// The names given.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_records_itself_and_what_is_below_it_only() {
        let f = TopicFilter::parse("/ee/pose, /controller,/wrench/ideal_contact").unwrap();
        for yes in [
            "/ee/pose",
            "/ee/pose/arm1",
            "/controller/cartesian_impedance",
            "/wrench/ideal_contact/arm0",
        ] {
            assert!(f.wants(yes), "{yes}");
        }
        assert!(
            f.wants("/diagnostics"),
            "how a run ended is always recorded"
        );
        for no in [
            "/ee/target",
            "/wrench/ideal_contact_true",
            "/ee/poses",
            "/tf",
            "/",
        ] {
            assert!(!f.wants(no), "{no}");
        }
        assert_eq!(f.names().len(), 3);
    }

    #[test]
    fn a_name_above_topics_records_them_all() {
        let f = TopicFilter::parse("/wrench").unwrap();
        assert!(f.wants("/wrench/contact") && f.wants("/wrench/flange/arm1"));
        assert!(!f.wants("/ee/pose"));
    }

    #[test]
    fn unknown_or_malformed_names_are_refused_with_the_list() {
        for bad in [
            "",
            "/ee/poses",
            "ee/pose",
            "/ee/pose/",
            "/",
            "/ee//pose",
            "/tf,",
            "/e e",
        ] {
            let e = TopicFilter::parse(bad).expect_err(bad).to_string();
            assert!(e.contains("topic"), "{bad}: {e}");
        }
        let e = TopicFilter::parse("/joint_state").unwrap_err().to_string();
        assert!(
            e.contains("/joint_states") && e.contains("/joint_state`"),
            "{e}"
        );
        assert!(TopicFilter::new::<&str>(&[]).is_err());
    }
}
