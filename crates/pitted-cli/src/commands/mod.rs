//! One module per subcommand; `common` holds the options they share.

pub mod albedo;
pub mod brdf;
pub mod common;
pub mod serve;
