//! The `thermoflex` command-line tool.
fn main() {
    let scene = thermoflex::scene::default_scene();
    println!("{}", scene.name);
}
