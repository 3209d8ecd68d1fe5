# plant/: Simbody. The only folder whose sources include Simbody headers (compiled with -UNDEBUG via palpate::simbody).
palpate_add_library(NAME palpate_plant DIR . DEPS palpate_framework palpate_robot palpate_sensors palpate::simbody)
# The skin solve loops over hundreds of contact columns per evaluation: without errno from std::sqrt its skin law
# vectorizes (two columns per instruction on baseline x86-64, four in the AVX2 clone of SkinContact::Evaluate).
# Nothing in palpate reads errno after a math call. skin_contact_benchmark, 30 00 at 10 N, baseline build: 200
# patches 55.6 us -> 46.3 us, 800 patches 224 us -> 187 us (fastest of six runs each, side by side).
set_source_files_properties(skin_contact.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
