# plant/: Simbody. The only folder whose sources include Simbody headers (compiled with -UNDEBUG via palpate::simbody).
palpate_add_library(NAME palpate_plant DIR . DEPS palpate_framework palpate_robot palpate_sensors palpate::simbody)
