fn main() {
    std::process::exit(conica::app::cli::run());
}
