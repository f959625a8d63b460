fn main() -> std::process::ExitCode {
    cagefree_editor::cli::main()
}
