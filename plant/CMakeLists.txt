# plant/: Simbody. The only folder whose sources include Simbody headers (compiled with -UNDEBUG via palpate::simbody).
palpate_add_library(NAME palpate_plant DIR . DEPS palpate_framework palpate_robot palpate_sensors palpate::simbody)
# The skin solve loops over hundreds of contact columns per evaluation: without errno from std::sqrt its skin law
# vectorizes (two columns per instruction on baseline x86-64, four in the AVX2 clone of SkinContact::Evaluate).
# Nothing in palpate reads errno after a math call. skin_contact_benchmark, 30 00 at 10 N, baseline build: 200
# patches 55.6 us -> 46.3 us, 800 patches 224 us -> 187 us (fastest of six runs each, side by side).
# -fno-trapping-math: nothing in palpate tests or traps floating-point exceptions; without it GCC keeps the
# comparisons of the branch-free selects (a column on or off its branch) as branches, and those loops stay scalar.
# -fopenmp-simd: only the "#pragma omp simd" hints (no OpenMP runtime), so that the loops that sum over the columns
# (volume, Schur complement, forces) vectorize too, with their sums in any order.
set_source_files_properties(skin_contact.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
