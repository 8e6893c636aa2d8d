// The .vm reader: line by line, names resolved to earlier lines.
#include "kit/vm_file.hpp"

#include "kit/scene_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace kit {

namespace {
const char* kOpcodes = "var-x, var-y, var-z, const, add, sub, mul, neg, square, sqrt, min, max";

bool opcode_of(const std::string& word, Expression::Op& op) {
    using Op = Expression::Op;
    for (Op o : {Op::var_x, Op::var_y, Op::var_z, Op::constant, Op::add, Op::sub, Op::mul, Op::neg,
                 Op::square, Op::sqrt, Op::min, Op::max})
        if (word == Expression::keyword(o)) return op = o, true;
    return false;
}
}  // namespace

Expression parse_vm(const std::string& text, const std::string& file) {
    Expression e;
    std::unordered_map<std::string, int> index;  // name -> instruction
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        const size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string s; words >> s;) w.push_back(s);
        if (w.empty()) continue;
        auto fail = [&](const std::string& message) { throw SceneError(file, number, 1, message); };
        if (w.size() < 2) fail("expected 'name opcode args...', found only '" + w[0] + "'");
        Expression::Instr instr{};
        if (!opcode_of(w[1], instr.op))
            fail("unknown opcode '" + w[1] + "'; expected one of " + kOpcodes);
        const int want = instr.op == Expression::Op::constant ? 1 : Expression::arity(instr.op);
        if (int(w.size()) - 2 != want)
            fail("'" + w[1] + "' takes " + std::to_string(want) + " argument" +
                 (want == 1 ? "" : "s") +
                 (instr.op == Expression::Op::constant ? " (a number)" : "") + ", found " +
                 std::to_string(w.size() - 2));
        if (instr.op == Expression::Op::constant) {
            errno = 0;
            char* end = nullptr;
            instr.c = std::strtof(w[2].c_str(), &end);
            if (*end != '\0' || errno == ERANGE || !std::isfinite(instr.c))
                fail("expected a finite number for 'const', found '" + w[2] + "'");
        } else {
            int* args[2] = {&instr.a, &instr.b};
            for (int i = 0; i < want; ++i) {
                auto it = index.find(w[2 + i]);
                if (it == index.end())
                    fail("'" + w[2 + i] +
                         "' is used before its definition (each argument names an "
                         "earlier line)");
                *args[i] = it->second;
            }
        }
        if (!index.emplace(w[0], int(e.code.size())).second)
            fail("'" + w[0] + "' is defined a second time (a name is given once)");
        e.code.push_back(instr);
        e.names.push_back(w[0]);
    }
    if (e.code.empty())
        throw SceneError(file, 0, 0, "has no instructions (expected a .vm expression)");
    return e;
}

Expression load_vm(const std::string& path) {
    if (!std::filesystem::is_regular_file(path))
        throw SceneError(path, 0, 0,
                         std::filesystem::exists(path) ? "is not a file (expected a .vm file)"
                                                       : "no such .vm file");
    std::ifstream in(path);
    if (!in) throw SceneError(path, 0, 0, "cannot open the .vm file");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_vm(ss.str(), path);
}

std::string vm_to_text(const Expression& e) {
    std::ostringstream out;
    out.precision(9);
    auto name = [&](int k) {
        if (size_t(k) < e.names.size() && !e.names[k].empty()) return e.names[k];
        std::ostringstream s;
        s << '_' << std::hex << k;
        return s.str();
    };
    for (size_t k = 0; k < e.code.size(); ++k) {
        const Expression::Instr& in = e.code[k];
        out << name(int(k)) << ' ' << Expression::keyword(in.op);
        if (in.op == Expression::Op::constant) out << ' ' << in.c;
        const int n = Expression::arity(in.op);
        if (n >= 1) out << ' ' << name(in.a);
        if (n >= 2) out << ' ' << name(in.b);
        out << '\n';
    }
    return out.str();
}

bool is_vm_path(const std::string& path) {
    return path.size() > 3 && path.compare(path.size() - 3, 3, ".vm") == 0;
}

Scene vm_scene(const std::string& path) {
    Scene s;
    auto slash = path.find_last_of('/');
    s.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
    // z is free: the 2D function is a slab of depth 0.2 in 3D (x, y in [-1, 1] hold the picture).
    s.root = intersect({expression(load_vm(path)), box({1.0f, 1.0f, 0.1f})});
    s.camera = Camera{{0.35f, -0.5f, 3.2f}, {0.0f, 0.0f, 0.0f}, {0, 1, 0}, 40.0f, 640, 640};
    s.light = {1.5f, 2.0f, 4.0f};
    return s;
}

}  // namespace kit
