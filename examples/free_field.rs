//! The seed's free-field case (4 g PETN, 1 m deep) through all stages of the hybrid SPH–BEM
//! pipeline, compared with the experiment and the seed.
//!
//! Run: `cargo run --release --example free_field [-- --fine]`. Output in `output/free_field/`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    undex::driver::pipeline::main_for(undex::driver::cases::CaseConfig::free_field)
}
