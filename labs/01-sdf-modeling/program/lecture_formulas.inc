// Lab 01's code panel: each task's functions in the lecture's notation. This file is the
// instructor's (the student kit leaves it out, as it holds the answers); without it the panel
// shows the contracts instead.
/// One line per function of a task, in the lecture's notation (at most ~36 characters).
std::vector<std::string> lecture_formula(const std::string& name) {
    if (name == "sdSphere") return {"sdSphere(p, r) = length(p) - r"};
    if (name == "sdBox")
        return {"sdBox(p, b):  q = abs(p) - b", "  length(max(q,0)) + min(maxc(q),0)"};
    if (name == "sdTorus") return {"sdTorus(p, (R, r)):", "  length((length(p.xz)-R, p.y)) - r"};
    if (name == "sdCylinder")
        return {"sdCylinder(p, r, h):", "  d = abs((length(p.xz), p.y)) - (r,h)",
                "  min(maxc(d),0) + length(max(d,0))", "maxc(q) = max(q.x, q.y, q.z)"};
    if (name == "opUnion") return {"opUnion(a, b) = min(a, b)"};
    if (name == "opIntersection") return {"opIntersection(a, b) = max(a, b)"};
    if (name == "opSubtraction") return {"opSubtraction(a, b) = max(a, -b)"};
    if (name == "opSmoothUnion")
        return {"opSmoothUnion(a, b, k):", "  h = max(k - abs(a - b), 0) / k",
                "  min(a, b) - h*h*k/4"};
    if (name == "opRigid") return {"opRigid(p, R, t) = R^T (p - t)"};
    if (name == "opScale") return {"opScale(p, s, f) = f(p / s) * s"};
    if (name == "opRepeat") return {"opRepeat(p, c) = p - c round(p/c)"};
    return {name};
}
