//! One module per subcommand; `common` holds the options they share.

pub mod albedo;
pub mod brdf;
pub mod common;
pub mod export;
pub mod fit;
pub mod histogram;
pub mod imaging_args;
pub mod report;
pub mod serve;
pub mod texton;
pub mod texton_grid;
pub mod texture;
pub mod wall_args;
