//! The imposed crack (physics.md §7), in one place: the path surface ([`path`]), the gradual
//! release law ([`law`]), the fronts and the path beams they pass ([`front`]), the release of
//! those beams and its booking in the ledger, step by step or at once ([`release`]), and the
//! typed speed the fronts run at ([`speed`]).

pub mod front;
pub mod law;
pub mod path;
pub mod release;
pub mod speed;

pub use front::Crack;
pub use law::release_factor;
pub use path::{CrackPath, Fronts};
pub use speed::CrackSpeed;
