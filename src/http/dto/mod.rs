//! Wire types: the JSON bodies of the API, with their OpenAPI schemas, and their
//! conversions to and from the domain's types. The domain carries no wire rules; a field
//! renamed here changes the contract, not the computation.

pub mod analysis;
pub mod bounds;
pub mod flutter;
pub mod harmonics;
pub mod modal;
pub mod models;
pub mod records;
pub mod reference;
pub mod response;
pub mod selection;
pub mod store;

pub use analysis::*;
pub use flutter::*;
pub use harmonics::*;
pub use modal::*;
pub use models::*;
pub use records::*;
pub use reference::*;
pub use response::*;
pub use selection::*;
pub use store::*;
