//! How many recorded messages of one kind `ltgad replay` reproduced. A frame is final a fixed
//! time after its scan ([`infer::lag`]), and at a segment's end its last frames come out with
//! the next scan, so a recorded message and its replayed twin need not come at the same point
//! of the file: each is matched by the scan it belongs to (segment, sensor time, receive time),
//! whichever comes first.

use std::collections::VecDeque;

/// Unmatched messages kept on either side at most (a replay that never matches does not grow).
const KEEP: usize = 4096;

/// The scan a message belongs to: segment, sensor time (ms), host receive time (ns).
pub type Key = (u64, u64, u64);

/// The recorded and replayed messages of one kind, matched by [`Key`].
#[derive(Debug)]
pub struct Agreement<T> {
    recorded: u64,
    reproduced: u64,
    first_difference: Option<(String, String)>,
    waiting_recorded: VecDeque<(Key, String)>,
    waiting_replayed: VecDeque<(Key, String)>,
    comparable: fn(&T) -> T,
}

impl<T: serde::Serialize> Agreement<T> {
    /// Messages compared as JSON after `comparable` (which clears what measures the run, such as
    /// the latency).
    pub fn new(comparable: fn(&T) -> T) -> Agreement<T> {
        Agreement {
            recorded: 0,
            reproduced: 0,
            first_difference: None,
            waiting_recorded: VecDeque::new(),
            waiting_replayed: VecDeque::new(),
            comparable,
        }
    }

    fn text(&self, m: &T) -> String {
        serde_json::to_string(&(self.comparable)(m)).unwrap_or_default()
    }

    /// A recorded message of the scan `key`.
    pub fn recorded(&mut self, key: Key, message: &T) {
        self.recorded += 1;
        let want = self.text(message);
        match take(&mut self.waiting_replayed, key) {
            Some(got) => self.judge(want, &got),
            None => push(&mut self.waiting_recorded, (key, want)),
        }
    }

    /// A replayed message of the scan `key`.
    pub fn replayed(&mut self, key: Key, message: &T) {
        let got = self.text(message);
        match take(&mut self.waiting_recorded, key) {
            Some(want) => self.judge(want, &got),
            None => push(&mut self.waiting_replayed, (key, got)),
        }
    }

    fn judge(&mut self, want: String, got: &str) {
        if want == got {
            self.reproduced += 1;
        } else {
            self.first_difference.get_or_insert((want, got.to_string()));
        }
    }

    /// The replay is over: recorded messages never replayed are differences.
    pub fn finish(&mut self) {
        if let Some((_, want)) = self.waiting_recorded.pop_front() {
            self.first_difference
                .get_or_insert((want, "nothing".to_string()));
        }
        self.waiting_recorded.clear();
    }

    /// "; N of M recorded WHAT reproduced exactly NOTE" and the first difference, if any were
    /// recorded.
    pub fn describe(&self, what: &str, note: &str) -> (String, String) {
        if self.recorded == 0 {
            return (String::new(), String::new());
        }
        let counts = format!(
            "; {} of {} recorded {what} reproduced exactly{note}",
            self.reproduced, self.recorded
        );
        let difference = match &self.first_difference {
            Some((want, got)) => {
                format!("\nfirst difference in the {what}:\n  recorded {want}\n  replayed {got}")
            }
            None => String::new(),
        };
        (counts, difference)
    }
}

/// Removes and returns the message of `key`; the ones before it had no twin and are dropped.
fn take(queue: &mut VecDeque<(Key, String)>, key: Key) -> Option<String> {
    let at = queue.iter().position(|(k, _)| *k == key)?;
    queue.drain(..at);
    queue.pop_front().map(|(_, m)| m)
}

fn push(queue: &mut VecDeque<(Key, String)>, item: (Key, String)) {
    if queue.len() == KEEP {
        queue.pop_front();
    }
    queue.push_back(item);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_match_by_scan_in_either_order_and_the_unmatched_are_differences() {
        let mut a: Agreement<u32> = Agreement::new(|x| *x);
        a.recorded((0, 25, 1), &7);
        a.replayed((0, 0, 0), &5);
        a.replayed((0, 25, 1), &7);
        a.replayed((0, 50, 2), &8);
        a.recorded((0, 50, 2), &8);
        a.recorded((0, 75, 3), &9);
        a.replayed((0, 75, 3), &10);
        a.recorded((1, 0, 4), &1);
        a.finish();
        let (counts, diff) = a.describe("values", "");
        assert_eq!(counts, "; 2 of 4 recorded values reproduced exactly");
        assert!(diff.contains("recorded 9\n  replayed 10"), "{diff}");
        let mut b: Agreement<u32> = Agreement::new(|x| *x);
        b.recorded((1, 0, 4), &1);
        b.finish();
        assert!(b.describe("values", "").1.contains("replayed nothing"));
    }
}
