//! Messages shown to the user (the last one in the status line), each with its
//! severity, decided where the message is made rather than read back from its text.

use std::collections::VecDeque;

/// How serious a message is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// A report of something done (a file saved, a map loaded).
    Info,
    /// Something the user should know; the viewer goes on as asked.
    Warning,
    /// Something failed; in screenshot mode it ends the run.
    Error,
}

/// One message for the user.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    /// How serious it is.
    pub severity: Severity,
    /// The text shown.
    pub text: String,
}

impl Message {
    /// A report of something done.
    pub fn info(text: String) -> Self {
        Self {
            severity: Severity::Info,
            text,
        }
    }

    /// A warning.
    pub fn warning(text: String) -> Self {
        Self {
            severity: Severity::Warning,
            text,
        }
    }

    /// A failure.
    pub fn error(text: String) -> Self {
        Self {
            severity: Severity::Error,
            text,
        }
    }
}

/// How many messages the viewer keeps.
const KEPT: usize = 6;

/// The last few messages, oldest first.
#[derive(Default)]
pub struct Messages {
    list: VecDeque<Message>,
}

impl Messages {
    /// Adds a message, dropping the oldest beyond the kept number.
    pub fn say(&mut self, m: Message) {
        self.list.push_back(m);
        while self.list.len() > KEPT {
            self.list.pop_front();
        }
    }

    /// The texts, oldest first.
    pub fn texts(&self) -> impl Iterator<Item = &String> {
        self.list.iter().map(|m| &m.text)
    }

    /// The newest message.
    pub fn last(&self) -> Option<&Message> {
        self.list.back()
    }
}
