//! `snn-nav`: the project's command line.
fn main() {
    println!("snn-nav: under construction");
}
