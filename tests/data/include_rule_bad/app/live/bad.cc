// Planted: a library that writes to the process's streams itself.
#define SAY() std::cout << "hello\n"
