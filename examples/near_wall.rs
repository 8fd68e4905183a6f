//! The main job: the seed's near-wall case (4 g PETN, 0.19 m above a rigid plate, 1 m deep) through
//! all stages of the hybrid SPH–BEM pipeline, compared with the experiment and the seed.
//!
//! Run: `cargo run --release --example near_wall [-- --fine]`. Output in `output/near_wall/`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    undex::driver::pipeline::main_for(undex::driver::cases::CaseConfig::near_wall)
}
