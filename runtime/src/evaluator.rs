//! The one interface between controllers and whatever computes a static map.
//!
//! A fuzzy-PID corner asks "given (e, ec), what are (dKp, dKi, dKd)?" once per control
//! step. The answer may come from the exact inference engine, a compiled lookup table or
//! generated firmware code; the controller does not care which. `&mut self` because some
//! engines keep state between calls (fuzzylite's lock-previous).

/// A map from a fixed number of inputs to a fixed number of outputs.
pub trait Evaluator: Send {
    /// Number of inputs `evaluate` reads.
    fn n_inputs(&self) -> usize;
    /// Number of outputs `evaluate` writes.
    fn n_outputs(&self) -> usize;
    /// Writes the outputs for `inputs` into `outputs`. Both slices have exactly the
    /// lengths above; implementations may panic otherwise (a programming error).
    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]);
    /// A fresh, independent copy, so that each corner of the car owns its own state.
    fn boxed_clone(&self) -> Box<dyn Evaluator>;

    /// Whether `evaluate` keeps no state between calls, so that its outputs depend on the
    /// inputs alone and one instance may serve all four corners through
    /// [`Evaluator::evaluate_batch`] instead of four clones. `false` unless an
    /// implementation knows better: a stateful map shared between corners would mix their
    /// histories.
    fn is_stateless(&self) -> bool {
        false
    }

    /// Evaluates several points at once: `inputs` holds `n` points of
    /// [`Evaluator::n_inputs`] values each, back to back, and `outputs` receives their
    /// `n` × [`Evaluator::n_outputs`] values in the same order, as `n` calls of `evaluate`
    /// in order would. One call per control step instead of one per corner; an
    /// implementation may override it to skip the per-point dispatch and checks.
    ///
    /// # Panics
    /// If the map has no inputs or the slice lengths do not hold the same number of points.
    fn evaluate_batch(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        let (n, m) = (self.n_inputs(), self.n_outputs());
        assert!(
            n > 0 && inputs.len().is_multiple_of(n) && inputs.len() / n * m == outputs.len(),
            "batch lengths"
        );
        for (x, y) in inputs.chunks_exact(n).zip(outputs.chunks_exact_mut(m)) {
            self.evaluate(x, y);
        }
    }
}
