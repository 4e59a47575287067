//! Solo-12 client (filled by later issues).
