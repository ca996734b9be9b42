// The beach drivers' main, compiled once into the library both drivers link (examples/CMakeLists.txt);
// the solvers are compiled in beach_wcsph.cpp and beach_isph.cpp, side by side.
#include "beach_driver.hpp"

namespace beach {

int main(int argc, char** argv, const char* program, const char* about, Options opt) {
    return examples::driver_main(program, [&] {
        if (!parse(argc, argv, program, about, opt)) return 0;
        check_options(opt);
        const auto control = load_control(opt);
        examples::prepare_output_folder(opt.out);
        if (opt.threads > 0) shoal::set_threads(opt.threads);
        if (opt.solver == "wcsph") return simulate_wcsph(program, opt, control);
        return simulate_isph(program, opt, control);
    });
}

}  // namespace beach
