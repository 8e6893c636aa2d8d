// The text scene format: a tokenizer that keeps line and column, and a recursive-descent parser.
#include "kit/scene_file.hpp"

#include "kit/vm_file.hpp"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace kit {

SceneError::SceneError(const std::string& file, int l, int c, const std::string& message)
    : std::runtime_error(l > 0 ? file + ":" + std::to_string(l) + ":" + std::to_string(c) + ": " +
                                     message
                               : file + ": " + message),
      line(l), column(c) {}

namespace {

std::string fmt_g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

struct Token {
    std::string text;  // empty at the end of the file
    int line = 0, column = 0;
};

/// The name of a control byte, for the message that rejects it ("NUL", "0x07").
std::string control_name(unsigned char c) {
    if (c == 0) return "NUL (0x00)";
    if (c == 0x7f) return "DEL (0x7f)";
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", c);
    return buf;
}

std::vector<Token> tokenize(const std::string& text, const std::string& file) {
    std::vector<Token> tokens;
    int line = 1, col = 1;
    size_t i = 0;
    auto advance = [&] {
        if (text[i] == '\n') ++line, col = 1;
        else ++col;
        ++i;
    };
    while (i < text.size()) {
        char c = text[i];
        const auto u = static_cast<unsigned char>(c);
        // A scene file is text: tab, newline and carriage return are the only control bytes
        // (a NUL inside "0.\0" must not cut a number short), in comments too.
        if ((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f)
            throw SceneError(file, line, col,
                             "a control byte " + control_name(u) +
                                 " in the text (a scene file is plain text; was it saved as "
                                 "binary or cut?)");
        if (c == '#') {
            while (i < text.size() && text[i] != '\n') {
                const auto b = static_cast<unsigned char>(text[i]);
                if ((b < 0x20 && text[i] != '\t' && text[i] != '\r') || b == 0x7f)
                    throw SceneError(file, line, col,
                                     "a control byte " + control_name(b) +
                                         " in a comment (a scene "
                                         "file is plain text; was it saved as binary or cut?)");
                advance();
            }
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            advance();
        } else if (c == '{' || c == '}') {
            tokens.push_back({std::string(1, c), line, col});
            advance();
        } else {
            Token t{"", line, col};
            while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
                   text[i] != '{' && text[i] != '}' && text[i] != '#' &&
                   static_cast<unsigned char>(text[i]) >= 0x20 && text[i] != 0x7f) {
                t.text += text[i];
                advance();
            }
            tokens.push_back(t);
        }
    }
    tokens.push_back({"", line, col});
    return tokens;
}

const char* kNodeList = "sphere, box, torus, cylinder, plane, union, intersection, subtraction, "
                        "smooth_union, translate, rotate, scale, repeat, expression";

bool has_shape(const Node& root);

class Parser {
public:
    Parser(const std::string& text, std::string file)
        : tokens_(tokenize(text, file)), file_(std::move(file)) {}

    Scene parse() {
        Scene scene;
        scene.camera = Camera{};
        std::vector<Node> nodes;
        while (!at_end()) {
            if (peek().text == "camera") {
                if (seen_camera_) fail(peek(), "a second 'camera' line; a scene has one camera");
                seen_camera_ = true;
                parse_camera(scene.camera);
            } else if (peek().text == "light") {
                next();
                scene.light = number3("the light position");
            } else {
                if (first_node_.line == 0) first_node_ = peek();
                nodes.push_back(parse_node());
            }
        }
        scene.root = nodes.size() == 1 ? std::move(nodes[0]) : unite(std::move(nodes));
        if (!allow_empty && !has_shape(scene.root))
            fail(first_node_.line > 0 ? first_node_ : peek(),
                 first_node_.line > 0
                     ? "the scene draws nothing: no shape inside '" + first_node_.text +
                           "' (expected a shape such as 'sphere 1' somewhere in the tree)"
                     : "the scene is empty: no shape, only a camera, a light or comments "
                       "(expected a shape such as 'sphere 1')");
        return scene;
    }
    bool allow_empty = true;

private:
    const Token& peek() const { return tokens_[pos_]; }
    const Token& next() { return tokens_[pos_ < tokens_.size() - 1 ? pos_++ : pos_]; }
    bool at_end() const { return peek().text.empty(); }
    static std::string shown(const Token& t) {
        return t.text.empty() ? "the end of the file" : "'" + t.text + "'";
    }
    [[noreturn]] void fail(const Token& t, const std::string& message) const {
        throw SceneError(file_, t.line, t.column, message);
    }

    float number(const std::string& what) {
        const Token& t = next();
        if (t.text.empty())
            fail(t, "expected a number for " + what + ", found the end of the file");
        errno = 0;
        char* end = nullptr;
        const double d = std::strtod(t.text.c_str(), &end);
        const bool whole = *end == '\0';
        if (!whole || std::isnan(d) || (std::isinf(d) && errno != ERANGE))
            fail(t, "expected a number for " + what + ", found " + shown(t));
        // Named for what they are: the engine computes in float (about 1.2e-38 .. 3.4e38).
        if (std::isinf(d) || std::fabs(d) > double(FLT_MAX))
            fail(t, "the number " + shown(t) + " for " + what +
                        " overflows a float (the largest is about 3.4e38)");
        if ((d != 0 && std::fabs(d) < double(FLT_MIN)) || (d == 0 && errno == ERANGE))
            fail(t, "the number " + shown(t) + " for " + what +
                        " underflows a float (the smallest normal one is about 1.2e-38; write 0 "
                        "or scale the scene up)");
        return float(d);
    }
    vec3 number3(const std::string& what) {
        float x = number(what + " (x)");
        float y = number(what + " (y)");
        float z = number(what + " (z)");
        return {x, y, z};
    }

    void parse_camera(Camera& cam) {
        const Token at = next();  // "camera"
        while (!at_end()) {
            const std::string& key = peek().text;
            if (key == "eye") next(), cam.eye = number3("the camera's eye");
            else if (key == "target") next(), cam.target = number3("the camera's target");
            else if (key == "up") next(), cam.up = number3("the camera's up vector");
            else if (key == "fov") {
                const Token& t = next();
                cam.fov_y_deg = number("the camera's vertical field of view in degrees");
                if (!(cam.fov_y_deg > 0 && cam.fov_y_deg < 180))
                    fail(t, "the field of view must be between 0 and 180 degrees");
            } else if (key == "size") {
                const Token& t = next();
                float w = number("the image width in pixels"),
                      h = number("the image height in pixels");
                if (!(w >= 1 && h >= 1 && w <= 8192 && h <= 8192 && w == std::floor(w) &&
                      h == std::floor(h)))
                    fail(t, "the image size must be two whole numbers of pixels, 1 to 8192");
                cam.width = int(w), cam.height = int(h);
            } else break;
        }
        // Checked in double, so that a huge or tiny camera gets its own message.
        const dvec3 view = dvec3(cam.target) - dvec3(cam.eye);
        const double far = std::max(length(dvec3(cam.eye)), length(dvec3(cam.target)));
        if (!std::isfinite(length(cam.target - cam.eye)) || far > 1e18)
            fail(at, "the camera's eye and target are too far out (distances up to " + fmt_g(far) +
                         "; keep coordinates below about 1e18, float arithmetic "
                         "overflows beyond)");
        if (length(view) == 0 || length(cam.target - cam.eye) == 0)
            fail(at, "the camera's eye and target are the same point (or closer than float "
                     "precision)");
        if (length(dvec3(cam.up)) == 0) fail(at, "the camera's up vector is zero");
        if (!(length(cross(normalize(view), normalize(dvec3(cam.up)))) > 1e-6))
            fail(at, "the camera's up vector is along the view direction (eye to target)");
    }

    // Builders check parameters; their message gets this node's position.
    template <class F> Node checked(const Token& at, F&& build) {
        try {
            return build();
        } catch (const std::invalid_argument& e) { fail(at, e.what()); }
    }

    std::vector<Node> children(const Token& owner) {
        const Token& open = next();
        if (open.text != "{")
            fail(open,
                 "expected '{' to open the children of '" + owner.text + "', found " + shown(open));
        // The parser recurses once per level, and so does everything that walks the tree
        // (compiler, GLSL, intervals): the depth is capped here, for all of them.
        if (++depth_ > kMaxSceneDepth)
            fail(open, "the scene nests deeper than " + std::to_string(kMaxSceneDepth) +
                           " levels here; flatten it (a union takes any number of children, a "
                           "translate any number of shapes)");
        std::vector<Node> nodes;
        while (peek().text != "}") {
            if (at_end())
                fail(peek(), "expected '}' to close '" + owner.text + "' opened at line " +
                                 std::to_string(open.line) + ", found the end of the file");
            nodes.push_back(parse_node());
        }
        next();  // "}"
        --depth_;
        return nodes;
    }

    Node parse_node() {
        const Token& t = next();
        const std::string& k = t.text;
        if (k == "sphere") {
            float r = number("the sphere's radius");
            return checked(t, [&] { return sphere(r); });
        }
        if (k == "box") {
            vec3 b = number3("the box's half-extents");
            return checked(t, [&] { return box(b); });
        }
        if (k == "torus") {
            float R = number("the torus's major radius");
            float r = number("the torus's tube radius");
            return checked(t, [&] { return torus(R, r); });
        }
        if (k == "cylinder") {
            float r = number("the cylinder's radius");
            float h = number("the cylinder's half-height");
            return checked(t, [&] { return cylinder(r, h); });
        }
        if (k == "plane") {
            vec3 n = number3("the plane's normal");
            float d = number("the plane's offset");
            return checked(t, [&] { return plane(n, d); });
        }
        if (k == "union") return unite(children(t));
        if (k == "intersection") return intersect(children(t));
        if (k == "subtraction") {
            auto c = children(t);
            if (c.size() != 2)
                fail(t, "subtraction takes exactly 2 children (the shape, then what is cut "
                        "away), found " +
                            std::to_string(c.size()));
            return subtract(std::move(c[0]), std::move(c[1]));
        }
        if (k == "smooth_union") {
            float kk = number("the smooth union's blend width k");
            return smooth_unite(kk, children(t));  // k <= 0 is allowed: a plain union
        }
        if (k == "translate" || k == "rotate" || k == "scale" || k == "repeat") {
            Node n;
            if (k == "translate") {
                vec3 v = number3("the translation");
                n = checked(t, [&] { return translate(v, unite({})); });
            } else if (k == "rotate") {
                vec3 axis = number3("the rotation axis");
                float deg = number("the rotation angle in degrees");
                n = checked(t, [&] { return rotate(axis, deg, unite({})); });
            } else if (k == "scale") {
                float s = number("the scale factor");
                n = checked(t, [&] { return scale(s, unite({})); });
            } else {
                vec3 c = number3("the repetition period");
                n = checked(t, [&] { return repeat(c, unite({})); });
            }
            n.children = children(t);
            return n;
        }
        if (k == "expression") return parse_expression(t);
        if (k == "{" || k == "}")
            fail(t, std::string("expected a shape or an operation (") + kNodeList + "), found " +
                        shown(t));
        if (k.empty()) fail(t, "expected a shape or an operation, found the end of the file");
        fail(t, std::string("unknown node '") + k + "'; expected one of " + kNodeList);
    }

    // expression { name opcode args...  ... }: the .vm instructions (kit/vm_file.hpp) in braces;
    // names are local to the braces, and the last instruction is the value.
    Node parse_expression(const Token& owner) {
        const Token& open = next();
        if (open.text != "{")
            fail(open,
                 "expected '{' to open the instructions of 'expression', found " + shown(open));
        Expression e;
        std::map<std::string, int> index;
        while (peek().text != "}") {
            if (at_end())
                fail(peek(), "expected '}' to close 'expression' opened at line " +
                                 std::to_string(open.line) + ", found the end of the file");
            const Token name = next();
            const Token op = next();
            Expression::Instr in{};
            bool known = false;
            for (int o = 0; o <= int(Expression::Op::max); ++o)
                if (op.text == Expression::keyword(Expression::Op(o)))
                    in.op = Expression::Op(o), known = true;
            if (!known)
                fail(op, "unknown opcode " + shown(op) + " after '" + name.text +
                             "'; expected one of var-x, var-y, var-z, const, add, sub, mul, neg, "
                             "square, sqrt, min, max");
            if (in.op == Expression::Op::constant) {
                in.c = number("the value of 'const'");
            } else {
                const int n = Expression::arity(in.op);
                int* args[2] = {&in.a, &in.b};
                for (int i = 0; i < n; ++i) {
                    const Token& arg = next();
                    auto it = index.find(arg.text);
                    if (it == index.end())
                        fail(arg, "'" + op.text + "' takes " + std::to_string(n) + " argument" +
                                      (n == 1 ? "" : "s") +
                                      ", the names of earlier instructions; " + shown(arg) +
                                      " is not one");
                    *args[i] = it->second;
                }
            }
            if (!index.emplace(name.text, int(e.code.size())).second)
                fail(name, "'" + name.text + "' is defined a second time (a name is given once)");
            e.code.push_back(in);
            e.names.push_back(name.text);
        }
        next();  // "}"
        if (e.code.empty()) fail(owner, "an expression needs at least one instruction");
        return expression(std::move(e));
    }

    std::vector<Token> tokens_;
    std::string file_;
    size_t pos_ = 0;
    int depth_ = 0;
    bool seen_camera_ = false;
    Token first_node_;
};

/// Whether a tree holds a primitive (walked with a stack: no recursion).
bool has_shape(const Node& root) {
    std::vector<const Node*> todo{&root};
    while (!todo.empty()) {
        const Node* n = todo.back();
        todo.pop_back();
        if (n->kind <= NodeKind::plane) return true;
        for (const Node& c : n->children) todo.push_back(&c);
    }
    return false;
}

void write_node(std::ostringstream& out, const Node& n, int depth) {
    std::string pad(2 * depth, ' ');
    auto v3 = [](vec3 v) {
        std::ostringstream s;
        s.precision(9);
        s << v.x << ' ' << v.y << ' ' << v.z;
        return s.str();
    };
    out << pad << node_keyword(n.kind);
    out.precision(9);
    switch (n.kind) {
    case NodeKind::sphere: out << ' ' << n.s; break;
    case NodeKind::box: out << ' ' << v3(n.v); break;
    case NodeKind::torus:
    case NodeKind::cylinder: out << ' ' << n.v.x << ' ' << n.v.y; break;
    case NodeKind::plane: out << ' ' << v3(n.v) << ' ' << n.s; break;
    case NodeKind::smooth_union:
    case NodeKind::scale: out << ' ' << n.s; break;
    case NodeKind::translate:
    case NodeKind::repeat: out << ' ' << v3(n.v); break;
    case NodeKind::rotate: out << ' ' << v3(n.v) << ' ' << n.s; break;
    default: break;
    }
    bool leaf = n.kind <= NodeKind::plane;
    if (n.kind == NodeKind::expression) {
        out << " {\n";
        std::istringstream lines(vm_to_text(*n.expr));
        for (std::string l; std::getline(lines, l);) out << pad << "  " << l << "\n";
        out << pad << "}";
    } else if (!leaf) {
        out << " {\n";
        for (const Node& c : n.children) write_node(out, c, depth + 1);
        out << pad << "}";
    }
    out << "\n";
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
    Scene s = Parser(text, file).parse();
    return s;
}

Scene load_scene(const std::string& path) {
    if (is_vm_path(path)) return vm_scene(path);
    if (!std::filesystem::is_regular_file(path))
        throw SceneError(path, 0, 0,
                         std::filesystem::exists(path) ? "is not a file (expected a scene file)"
                                                       : "no such scene file");
    std::ifstream in(path);
    if (!in) throw SceneError(path, 0, 0, "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    Parser parser(ss.str(), path);
    parser.allow_empty = false;  // a file that draws nothing is a mistake, not a blank canvas
    Scene s = parser.parse();
    auto slash = path.find_last_of('/');
    s.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
    return s;
}

std::string scene_to_text(const Scene& s) {
    std::ostringstream out;
    out.precision(9);
    const Camera& c = s.camera;
    out << "camera eye " << c.eye.x << ' ' << c.eye.y << ' ' << c.eye.z << " target " << c.target.x
        << ' ' << c.target.y << ' ' << c.target.z << " up " << c.up.x << ' ' << c.up.y << ' '
        << c.up.z << " fov " << c.fov_y_deg << " size " << c.width << ' ' << c.height << "\n";
    out << "light " << s.light.x << ' ' << s.light.y << ' ' << s.light.z << "\n";
    write_node(out, s.root, 0);
    return out.str();
}

}  // namespace kit
