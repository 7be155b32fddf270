//! The method presets and parameter defaults as one JSON document (placeholder).
