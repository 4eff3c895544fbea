//! Inline SVG plots.
