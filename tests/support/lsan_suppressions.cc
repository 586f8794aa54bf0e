// LeakSanitizer's suppressions for third-party libraries that keep
// process-lifetime caches (fontconfig through graphviz and OpenCV's
// freetype, Mesa's OSMesa/llvmpipe, graphviz): not agrl's leaks. Linked
// into the tests and, in sanitizer builds, into agrl.

extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n"
         "leak:libOSMesa.so\n"
         "leak:libgallium\n"
         "leak:libLLVM\n"
         "leak:libgvc.so\n"
         "leak:libgvplugin\n"
         "leak:libpango\n"
         "leak:libcairo\n"
         "leak:libglib-2.0.so\n";
}
