fn main() -> std::process::ExitCode {
    // SAFETY: first thing in `main`, before any thread exists.
    let _runtime_dir = unsafe { cagefree_editor::runtime_dir::provide_runtime_dir() };
    cagefree_editor::cli::main()
}
