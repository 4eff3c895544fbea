//! Recurrent state the caller owns: a plain value that can be read, copied, stored and reset.
//!
//! Each graph's state is the list of its state tensors in the order of `model-spec.json`
//! (`h_in/c_in → h_out/c_out`); a reset sets every value to zero, which is the spec's initial
//! state. A [`State`] holds both graphs' states: the tracker's and the gait classifier's.

use crate::spec::StateSpec;

/// The state tensors of one graph, flattened row-major, in spec order.
#[derive(Debug, Clone, PartialEq)]
pub struct RecurrentState {
    /// One buffer per state tensor.
    pub tensors: Vec<Vec<f32>>,
}

impl RecurrentState {
    /// The initial (all-zero) state for a graph's state tensors.
    pub fn zeros(specs: &[StateSpec]) -> RecurrentState {
        RecurrentState {
            tensors: specs.iter().map(|s| vec![0.0; s.len()]).collect(),
        }
    }

    /// Sets every value to zero (the start of a segment).
    pub fn reset(&mut self) {
        for t in &mut self.tensors {
            t.fill(0.0);
        }
    }

    /// Whether every value is zero.
    pub fn is_zero(&self) -> bool {
        self.tensors.iter().flatten().all(|&v| v == 0.0)
    }
}

/// The recurrent state of the whole pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// The tracker's LSTM state.
    pub tracker: RecurrentState,
    /// The gait classifier's LSTM state.
    pub gait: RecurrentState,
}

impl State {
    /// Sets both graphs' state to zero.
    pub fn reset(&mut self) {
        self.tracker.reset();
        self.gait.reset();
    }
}
