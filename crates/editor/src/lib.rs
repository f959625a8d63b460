//! The cagefree editor and command line.
