//! What every layer above the report data may use: the error type
//! ([`error`]), the split of the user's tolerance ([`budget`]) and the memory
//! budget ([`memory`]).

pub mod budget;
pub mod error;
pub mod memory;
