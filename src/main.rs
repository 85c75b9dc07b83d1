//! `dea-web`: the browser app. Built for wasm32 by Trunk (`trunk build
//! --release --offline`); all of it lives in `dea::ui`, this only mounts.

#[cfg(target_arch = "wasm32")]
fn main() {
    dea::ui::mount();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!(
        "dea-web is the browser app. Build and serve it with `trunk serve --release --offline` \
         (or `trunk build --release --offline` into dist/); the CLI is `dea`."
    );
}
