//! The C side: the standard `fmi2*` functions ([`exports`], made the cdylib's unprefixed symbols by
//! [`crate::export_fmi2!`]) and the guards every one of them goes through ([`guard`]). This module holds
//! the crate's `unsafe` code (pointer arguments from the host), apart from the one call of the host's
//! logger in [`crate::logging`].

pub mod exports;
pub mod guard;
pub mod types;
