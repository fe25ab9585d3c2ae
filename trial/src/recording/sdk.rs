//! The SDK under the name its documentation uses: what the `rerun` umbrella crate's `sdk`
//! feature exports (re_sdk, and the archetypes, the components and datatypes used here), without
//! the umbrella's other dependencies (Cargo.toml says why).

pub use re_sdk::*;
pub use re_sdk_types::archetypes::*;
pub use re_sdk_types::components::{Color, FillMode, TextLogLevel};
pub use re_sdk_types::datatypes::Quaternion;
pub mod external {
    pub use re_log_encoding;
    pub use re_sdk::external::re_log_types;
}
