// std::string's members, compiled once, first in the kit's library. In C++20 every file that
// uses std::string carries its own weak copy of its members, so a program that needs one of
// them from the library would otherwise take the first archive member holding it, with all
// that member needs: the window, SDL and the web server in a lab's test program. This member
// holds them and nothing else. (The kit's `labkit_kit` lists it first.)
#include <string>

template class std::basic_string<char>;
