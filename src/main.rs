fn main() {
    let gpu = mps_wheel::gpu::Gpu::new().unwrap();
    println!("{}", gpu.describe());
}
