//! The integration tests, as one binary: faer and the server link once, not once per
//! file. Each module is one concern; `common` holds the shared fixtures (the bundled
//! model, the reference case, an in-process server and the real binary).

mod common;

mod bands;
mod browser;
mod container;
mod contract;
mod coupled;
mod coupled_http;
mod crash;
mod describing;
mod divergence;
mod ensemble;
mod flutter_bundled;
mod flutter_default;
mod flutter_mode;
mod flutter_oracle;
mod force_bands;
mod gateway;
mod homogeneous;
mod hostile;
mod http;
mod http_bundled;
mod http_limits;
mod memory;
mod modal_diagram;
mod modal_edge;
mod modal_http;
mod modal_lateral;
mod multimode;
mod nonlinear;
mod parsers_prop;
mod pg_store;
mod plots;
mod process;
mod records_validation;
mod replicas;
mod replicas_load;
mod response_http;
mod section_flat_plate;
mod store;
