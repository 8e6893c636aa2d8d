// The window's chrome: the HUD bar, the help overlay, the timeline, the code panel, the
// inspector and the banner, drawn with Cairo at the theme's scale.
#include "kit/window/chrome.hpp"

#include "kit/background.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace kit {

const char* compare_name(Compare c) {
    switch (c) {
    case Compare::yours: return "yours";
    case Compare::reference: return "reference";
    case Compare::difference: return "difference";
    }
    return "?";
}

namespace window_detail {

const vec3 panel_colour{0.07f, 0.08f, 0.10f};
const vec3 text_colour{1.0f};
const vec3 key_colour{1.0f, 0.80f, 0.30f};      // amber: keys stand out from what they do
const vec3 heading_colour{0.55f, 0.78f, 1.0f};  // light blue section headings
const vec3 lit_colour{1.0f, 0.80f, 0.30f};      // the current line of the pseudo-code
const vec3 warning_colour{0.75f, 0.10f, 0.08f};

Theme theme_for(ivec2 canvas, bool high_contrast) {
    Theme t;
    t.scale = std::max(1.0, std::min(canvas.x / 1280.0, canvas.y / 720.0));
    t.high_contrast = high_contrast;
    return t;
}

double bar_height(const Theme& t) { return std::round(t.body() * 1.7); }
double timeline_height(const Theme& t) { return std::round(t.body() * 2.2); }
double code_size(const Theme& t) { return std::max(18.0 * t.scale, t.body() * 0.86); }
constexpr double code_fraction = 0.34;  // of the window's width, when the view has code

/// Words of `text` in lines no wider than `width` at `size`.
std::vector<std::string> wrap(const Canvas& c, const std::string& text, double size, double width) {
    std::vector<std::string> lines;
    std::string line, word;
    auto flush_word = [&] {
        if (word.empty()) return;
        const std::string candidate = line.empty() ? word : line + " " + word;
        if (!line.empty() && c.text_width(candidate, size) > width) {
            lines.push_back(line);
            line = word;
        } else {
            line = candidate;
        }
        word.clear();
    };
    for (char ch : text) {
        if (ch == ' ') flush_word();
        else if (ch == '\n') flush_word(), lines.push_back(line), line.clear();
        else word += ch;
    }
    flush_word();
    if (!line.empty()) lines.push_back(line);
    return lines;
}

/// `text` shortened at a word to at most `width` at `size`, ending in "…" when shortened.
std::string elide(const Canvas& c, const std::string& text, double size, double width) {
    if (c.text_width(text, size) <= width) return text;
    std::string t = text;
    while (!t.empty()) {
        const size_t cut = t.find_last_of(' ');
        t = cut == std::string::npos ? std::string() : t.substr(0, cut);
        while (!t.empty() && (t.back() == ' ' || t.back() == '|')) t.pop_back();
        if (c.text_width(t + "…", size) <= width) return t + "…";
    }
    return "…";
}

void draw_hud_bar(Canvas& canvas, const Theme& t, const std::string& left,
                  const std::string& right) {
    const double w = canvas.width(), h = canvas.height();
    const double margin = 14 * t.scale, gap = 40 * t.scale;
    const double bar_h = bar_height(t);
    canvas.fill_rect(vec2(0.0f, float(h - bar_h)), vec2(float(w), float(bar_h)), panel_colour,
                     t.high_contrast ? 1.0 : 0.92);
    TextBox bar(canvas, vec2(0.0f, float(h - bar_h)), vec2(float(w), float(bar_h)));
    auto room = [&](double s) {
        return w - 2 * margin - (right.empty() ? 0 : gap + canvas.text_width(right, s, true));
    };
    double size = t.body();
    if (canvas.text_width(left, size) > room(size))
        size = std::max(t.small(), size * room(size) / canvas.text_width(left, size));
    std::string shown = left;
    if (canvas.text_width(shown, size) > room(size)) {
        const std::string sep = "   |   ";
        const size_t first = left.find(sep);
        if (first != std::string::npos) {
            const std::string rest = left.substr(first);
            const double rest_w = canvas.text_width(rest, size);
            shown = elide(canvas, left.substr(0, first), size, room(size) - rest_w) + rest;
        }
        shown = elide(canvas, shown, size, room(size));
    }
    const float baseline = float(h - bar_h * 0.5 + size * 0.36);
    if (!shown.empty()) canvas.text(vec2(float(margin), baseline), shown, size, text_colour);
    if (!right.empty())
        canvas.text(vec2(float(w - margin), baseline), right, size, key_colour,
                    Canvas::Align::right, true);
}

struct HelpRow {
    std::string key, what;
};
struct HelpSection {
    std::string heading;
    std::vector<HelpRow> rows;
};

const std::vector<HelpRow> timeline_keys = {
    {"Space / Backspace", "next / previous step"},
    {"Home / End", "first / last step"},
    {"G, a number, Enter", "go to that step"},
    {"click / drag the bar", "scrub"},
    {"P", "play / pause"},
    {"[ / ]", "slower / faster"},
};
const std::vector<HelpRow> shared_keys = {
    {"Y", "yours <-> reference"},
    {"D", "difference"},
    {"R", "reset"},
    {"Tab", "next mode"},
    {"+ / -", "main parameter"},
    {"mouse", "inspect values"},
    {"C", "high contrast"},
    {"S", "screenshot"},
    {"F", "fullscreen"},
    {"H", "this help"},
    {"Esc", "quit"},
};

/// "Space  one march step" -> {"Space", "one march step"}: the key ends at the first run of
/// two spaces or a tab; a line without one is a note across both columns.
HelpRow split_help_line(const std::string& line) {
    size_t at = line.find('\t');
    size_t two = line.find("  ");
    if (two != std::string::npos && (at == std::string::npos || two < at)) at = two;
    if (at == std::string::npos) return {"", line};
    size_t rest = line.find_first_not_of(" \t", at);
    return {line.substr(0, at), rest == std::string::npos ? "" : line.substr(rest)};
}

void draw_help_with(Canvas& canvas, const Theme& theme, const std::string& title,
                    const std::vector<std::string>& lines) {
    std::vector<HelpSection> sections{{"Timeline (every stepper)", timeline_keys},
                                      {"Every lab", shared_keys}};
    if (!lines.empty()) {
        HelpSection lab{"This lab", {}};
        for (const auto& l : lines) lab.rows.push_back(split_help_line(l));
        sections.push_back(lab);
    }
    const double W = canvas.width(), H = canvas.height();
    const double avail_w = W * 0.96, avail_h = H - bar_height(theme) - H * 0.03;

    // The sections go into columns, each column's sections stacked: all side by side, the
    // first two stacked beside the rest, or all stacked, whichever fits at the largest size.
    const size_t n = sections.size();
    std::vector<std::vector<std::vector<size_t>>> arrangements;
    {
        std::vector<std::vector<size_t>> side, pair, stack(1);
        for (size_t i = 0; i < n; ++i) side.push_back({i}), stack[0].push_back(i);
        arrangements.push_back(side);
        if (n == 3) arrangements.push_back({{0, 1}, {2}});
        arrangements.push_back(stack);
    }
    struct Layout {
        double s = 0, pad = 0, row = 0, col_gap = 0, title_h = 0, w = 0, h = 0;
        std::vector<double> key_w, col_w;  // per section
        std::vector<std::vector<size_t>> columns;
    };
    auto layout = [&](double s, const std::vector<std::vector<size_t>>& columns) {
        Layout L{s, s * 1.0, s * 1.45, s * 1.8, s * 2.3, 0, 0, {}, {}, columns};
        for (const auto& sec : sections) {
            double kw = 0, dw = canvas.text_width(sec.heading, s, true), note = 0;
            for (const auto& r : sec.rows) {
                if (r.key.empty()) {
                    note = std::max(note, canvas.text_width(r.what, s));
                } else {
                    kw = std::max(kw, canvas.text_width(r.key, s, true));
                    dw = std::max(dw, canvas.text_width(r.what, s));
                }
            }
            if (kw > 0) kw += s;  // gap between key and what it does
            L.key_w.push_back(kw);
            L.col_w.push_back(std::max(kw + dw, note));
        }
        const double title_w = canvas.text_width(title, s * 28 / 22, true) + s * 2 +
                               canvas.text_width("H close", s, true);
        double total_w = 0, total_h = 0;
        for (size_t c = 0; c < columns.size(); ++c) {
            double cw = 0, ch = 0;
            for (size_t k = 0; k < columns[c].size(); ++k) {
                const size_t i = columns[c][k];
                cw = std::max(cw, L.col_w[i]);
                ch += (sections[i].rows.size() + 1) * L.row + (k ? L.row * 0.5 : 0);
            }
            total_w += cw + (c ? L.col_gap : 0);
            total_h = std::max(total_h, ch);
        }
        L.w = 2 * L.pad + std::max(total_w, title_w);
        L.h = 2 * L.pad + L.title_h + total_h;
        return L;
    };
    auto fits = [&](const Layout& L) { return L.w <= avail_w && L.h <= avail_h; };
    // The largest size that fits, in any arrangement, never below the theme's small size.
    Layout L;
    bool found = false;
    for (double s = theme.body(); !found && s >= theme.small() - 1e-9;
         s = s > theme.small() ? std::max(theme.small(), s * 0.93) : 0) {
        for (const auto& arrangement : arrangements) {
            L = layout(s, arrangement);
            if (fits(L)) {
                found = true;
                break;
            }
        }
    }
    // Nothing fits at the theme's smallest size (high contrast's is larger): down to the
    // 18 px floor, then the arrangement that overflows least.
    for (double s = theme.small() * 0.95; !found && s >= 18 * theme.scale - 1e-9;
         s = s > 18 * theme.scale ? std::max(18 * theme.scale, s * 0.95) : 0) {
        for (const auto& arrangement : arrangements) {
            L = layout(s, arrangement);
            if (fits(L)) {
                found = true;
                break;
            }
        }
    }
    if (!found) {
        double best = 1e300;
        for (const auto& arrangement : arrangements) {
            Layout c = layout(18 * theme.scale, arrangement);
            const double over = std::max(c.w / avail_w, c.h / avail_h);
            if (over < best) best = over, L = c;
        }
    }
    const double s = L.s;

    const double x0 = std::max(0.0, std::round((W - L.w) / 2)),
                 y0 = std::max(0.0, std::round((avail_h - L.h) / 2));
    // Opaque: the picture under it would make the keys hard to read from the back row.
    canvas.fill_rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), panel_colour, 1.0);
    canvas.rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), heading_colour, 1.5);
    TextBox box(canvas, vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)));
    const double title_s = s * 28 / 22;
    canvas.text(vec2(float(x0 + L.pad), float(y0 + L.pad + title_s)), title, title_s, text_colour,
                Canvas::Align::left, true);
    canvas.text(vec2(float(x0 + L.w - L.pad), float(y0 + L.pad + title_s)), "H close", s,
                key_colour, Canvas::Align::right, true);

    double x = x0 + L.pad;
    for (const auto& column : L.columns) {
        double y = y0 + L.pad + L.title_h, cw = 0;
        for (size_t i : column) {
            const auto& sec = sections[i];
            cw = std::max(cw, L.col_w[i]);
            double cy = y + s;  // baseline of the heading
            canvas.text(vec2(float(x), float(cy)), sec.heading, s, heading_colour,
                        Canvas::Align::left, true);
            for (const auto& r : sec.rows) {
                cy += L.row;
                if (!r.key.empty())
                    canvas.text(vec2(float(x), float(cy)), r.key, s, key_colour,
                                Canvas::Align::left, true);
                canvas.text(vec2(float(x + (r.key.empty() ? 0 : L.key_w[i])), float(cy)), r.what, s,
                            text_colour);
            }
            y += (sec.rows.size() + 1.5) * L.row;
        }
        x += cw + L.col_gap;
    }
}

Layout layout_frame(const Canvas& canvas, const Theme& theme, const Steps& steps) {
    Layout L;
    const double W = canvas.width(), H = canvas.height();
    const double bottom = bar_height(theme);
    const bool timeline = steps.count > 0 || !steps.pending.empty();
    const double th = timeline ? timeline_height(theme) : 0;
    // The code panel's width is the window's, not its text's: the picture beside it keeps its
    // size from step to step (lines too long for it wrap, draw_code_panel).
    (void)canvas;
    const double code_w = steps.code.empty() ? 0 : std::round(code_fraction * W);
    L.stage.theme = theme;
    L.stage.at = vec2(0.0f);
    L.stage.size = vec2(float(W - code_w), float(std::max(1.0, H - bottom - th)));
    if (code_w > 0) {
        L.code_at = vec2(float(W - code_w), 0.0f);
        L.code_size = vec2(float(code_w), float(H - bottom - th));
    }
    if (timeline) {
        L.timeline_at = vec2(0.0f, float(H - bottom - th));
        L.timeline_size = vec2(float(W), float(th));
    }
    return L;
}

std::string step_text(const Steps& s) {
    return "step " + std::to_string(s.at) + " / " + std::to_string(s.count);
}

void draw_timeline(Canvas& c, Layout& L, const Theme& t, const Steps& s, bool playing, double speed,
                   const std::string& typing) {
    const vec2 at = L.timeline_at, size = L.timeline_size;
    c.fill_rect(at, size, t.high_contrast ? vec3(0.0f) : vec3(0.16f, 0.18f, 0.22f), 1.0);
    TextBox box(c, at, size);
    const double body = t.body(), mid = at.y + size.y * 0.5, base = mid + body * 0.36;
    const double margin = 14 * t.scale;
    std::string left = !typing.empty()      ? "go to step: " + typing + "_  (Enter)"
                       : !s.pending.empty() ? s.pending
                                            : step_text(s);
    const double left_w =
        std::max(c.text_width(left, body, true), c.text_width("step 8888 / 8888", body, true));
    c.text(vec2(float(at.x + margin), float(base)), left, body,
           typing.empty() ? text_colour : key_colour, Canvas::Align::left, true);
    char rate[48];
    std::snprintf(rate, sizeof rate, "%s %g/s", playing ? "playing" : "P play", speed);
    const double right_w = c.text_width("playing 256/s", body, true);
    c.text(vec2(float(at.x + size.x - margin), float(base)), rate, body,
           playing ? key_colour : text_colour, Canvas::Align::right, true);
    L.track_x0 = at.x + margin * 2 + left_w;
    L.track_x1 = at.x + size.x - margin * 2 - right_w;
    if (L.track_x1 <= L.track_x0 + 10) return;
    const float h = float(std::max(6.0, body * 0.3));
    c.fill_rect(vec2(float(L.track_x0), float(mid - h / 2)),
                vec2(float(L.track_x1 - L.track_x0), h), vec3(0.45f), 1.0);
    if (s.count > 0) {
        const double x = L.track_x0 + (L.track_x1 - L.track_x0) * double(s.at) / s.count;
        c.fill_rect(vec2(float(L.track_x0), float(mid - h / 2)), vec2(float(x - L.track_x0), h),
                    key_colour, 1.0);
        c.disc(vec2(float(x), float(mid)), body * 0.5, vec3(1.0f));
        c.circle(vec2(float(x), float(mid)), body * 0.5, vec3(0.1f), 2 * t.scale);
    }
}

/// `line` of code in pieces no wider than `width`: broken at spaces, the pieces after the
/// first indented two more than the line's own indent.
std::vector<std::string> wrap_code(const Canvas& c, const std::string& line, double size,
                                   double width) {
    if (c.code_width(line, size) <= width) return {line};
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    const std::string more(indent + 2, ' ');
    std::vector<std::string> out;
    std::string rest = line;
    while (c.code_width(rest, size) > width) {
        size_t cut = std::string::npos;
        for (size_t at = rest.find(' ', indent + 1); at != std::string::npos;
             at = rest.find(' ', at + 1)) {
            if (c.code_width(rest.substr(0, at), size) > width) break;
            cut = at;
        }
        if (cut == std::string::npos || cut <= more.size()) break;  // one long word: as it is
        out.push_back(rest.substr(0, cut));
        rest = more + rest.substr(rest.find_first_not_of(' ', cut));
    }
    out.push_back(rest);
    return out;
}

/// One method's block of the code panel, laid out (lines wrapped) at code size `cs`.
struct CodeBlock {
    std::string title, step;  ///< the step on the title's line, or on its own below it
    std::vector<std::pair<std::string, bool>> lines;  ///< wrapped, lit
    std::vector<std::string> values, description;
    double cs = 0, row = 0, height = 0;  ///< code size, row height, the block's height
    bool step_below = false;
};

CodeBlock layout_block(const Canvas& c, const Theme& t, const Steps& s, bool with_step, double cs,
                       double row_k, double width, bool describe, bool values) {
    CodeBlock b;
    b.cs = cs, b.row = cs * row_k;
    const double row = b.row;
    b.title = s.code_title;
    if (with_step)
        b.step = !s.pending.empty()      ? s.pending
                 : !s.step_label.empty() ? s.step_label
                                         : step_text(s);
    b.step_below =
        !b.step.empty() && c.text_width(b.title + "   " + b.step, t.small(), true) > width;
    b.height = t.body() * 1.25 + row * 0.4 + (b.step_below ? t.body() * 1.15 : 0);
    for (size_t i = 0; i < s.code.size(); ++i) {
        const bool lit = int(i) == s.line;
        for (const std::string& piece : wrap_code(c, "  " + s.code[i], cs, width))
            b.lines.push_back({piece, lit}), b.height += row;
    }
    // Values two to a row when they fit ("t = 1.25   d = 0.31"), one a row otherwise.
    std::string joined;
    for (const auto& [name, value] : s.values) {
        const std::string v = name + " = " + value;
        const std::string both = joined.empty() ? v : joined + "   " + v;
        if (!joined.empty() && c.code_width(both, cs) > width)
            b.values.push_back(joined), joined = v;
        else joined = both;
    }
    if (!joined.empty()) b.values.push_back(joined);
    if (!values) b.values.clear();
    std::vector<std::string> wrapped;
    for (const std::string& v : b.values)
        for (const std::string& piece : wrap_code(c, v, cs, width)) wrapped.push_back(piece);
    b.values = wrapped;
    if (!b.values.empty()) b.height += row * 0.3 + row * double(b.values.size());
    if (describe && !s.description.empty()) {
        b.description = wrap(c, s.description, t.small(), width);
        b.height += t.small() * 0.4 + t.small() * 1.4 * double(b.description.size());
    }
    return b;
}

void draw_code_panel(Canvas& c, const Layout& L, const Theme& t, const Steps& s) {
    const vec2 at = L.code_at, size = L.code_size;
    const vec3 bg = t.high_contrast ? vec3(0.0f) : vec3(0.11f, 0.12f, 0.15f);
    c.fill_rect(at, size, bg, 1.0);
    const double pad = t.body() * 0.8, width = size.x - 2 * pad;
    std::vector<const Steps*> methods{&s};
    for (const Steps& b : s.beside) methods.push_back(&b);
    const bool several = methods.size() > 1;
    // The largest code size (down to the 18 px floor) at which every block fits: with the
    // descriptions, then without them, then with closer rows, then with only the first
    // method's values (the others keep their lit line and step).
    std::vector<CodeBlock> blocks;
    const double floor = 18.0 * t.scale;
    struct Try {
        bool describe;
        double row_k;
        bool all_values;
    };
    const Try tries[] = {
        {true, 1.45, true}, {false, 1.45, true}, {false, 1.25, true}, {false, 1.2, false}};
    for (const Try& k : tries) {
        for (double cs = code_size(t);; cs = std::max(floor, cs * 0.92)) {
            std::vector<CodeBlock> tried;
            double h = 2 * pad;
            for (const Steps* m : methods) {
                const bool values = k.all_values || m == methods.front();
                tried.push_back(
                    layout_block(c, t, *m, several, cs, k.row_k, width, k.describe, values));
                h += tried.back().height + (tried.size() > 1 ? pad : 0);
            }
            if (h <= size.y || (cs <= floor && &k == &tries[3])) blocks = tried;
            if (!blocks.empty() || cs <= floor) break;
        }
        if (!blocks.empty()) break;
    }
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), at.x, at.y, size.x, size.y);
    cairo_clip(c.cr());
    TextBox box(c, at, size);
    double y = at.y + pad;
    for (const CodeBlock& b : blocks) {
        const double cs = b.cs, row = b.row;
        if (&b != &blocks.front()) {
            c.line(vec2(float(at.x + pad), float(y + pad * 0.3)),
                   vec2(float(at.x + size.x - pad), float(y + pad * 0.3)), vec3(0.45f), 1);
            y += pad;
        }
        const std::string title =
            b.step_below || b.step.empty() ? b.title : b.title + "   " + b.step;
        const double title_s = c.fit_size(title, t.body(), t.small(), width, true);
        c.text(vec2(float(at.x + pad), float(y + t.body())), title, title_s, heading_colour,
               Canvas::Align::left, true);
        if (b.step_below) {
            y += t.body() * 1.15;
            c.text(vec2(float(at.x + pad), float(y + t.body())), b.step,
                   c.fit_size(b.step, t.body(), t.small(), width, true), key_colour,
                   Canvas::Align::left, true);
        }
        y += t.body() * 1.25 + row * 0.4;
        for (const auto& [text, lit] : b.lines) {
            y += row;
            if (lit)
                c.fill_rect(vec2(float(at.x + pad * 0.4), float(y - cs * 1.05)),
                            vec2(float(size.x - pad * 0.8), float(row)), lit_colour, 1.0);
            std::string shown = text;
            if (lit && shown.size() >= 2 && shown[0] == ' ' && shown[1] == ' ') shown[0] = '>';
            c.code(vec2(float(at.x + pad), float(y)), shown, cs, lit ? vec3(0.05f) : vec3(0.92f),
                   lit);
        }
        if (!b.values.empty()) {
            y += row * 0.3;
            for (const std::string& v : b.values) {
                y += row;
                c.code(vec2(float(at.x + pad), float(y)), v, cs, key_colour);
            }
        }
        if (!b.description.empty()) {
            y += t.small() * 0.4;
            for (const auto& line : b.description) {
                y += t.small() * 1.4;
                c.text(vec2(float(at.x + pad), float(y)), line, t.small(), text_colour);
            }
        }
        y += row * 0.3;
    }
    cairo_restore(c.cr());
}

void draw_inspection(Canvas& c, const Theme& t, vec2 cursor, const Inspection& in,
                     const Stage& stage) {
    const double r = 9 * t.scale;
    c.circle(in.marker, r + 2 * t.scale, vec3(0.0f), 4 * t.scale);
    c.circle(in.marker, r, vec3(1.0f), 2 * t.scale);
    if (in.lines.empty()) return;
    const double s = t.small(), row = s * 1.35, pad = s * 0.5;
    double w = 0;
    for (const auto& l : in.lines) w = std::max(w, c.code_width(l, s));
    w += 2 * pad;
    const double h = row * in.lines.size() + pad;
    double x = cursor.x + 22 * t.scale, y = cursor.y + 22 * t.scale;
    if (x + w > stage.at.x + stage.size.x) x = cursor.x - 22 * t.scale - w;
    if (y + h > stage.at.y + stage.size.y) y = cursor.y - 22 * t.scale - h;
    x = std::max(double(stage.at.x), x), y = std::max(double(stage.at.y), y);
    c.fill_rect(vec2(float(x), float(y)), vec2(float(w), float(h)), panel_colour, 0.9);
    TextBox box(c, vec2(float(x), float(y)), vec2(float(w), float(h)));
    for (size_t i = 0; i < in.lines.size(); ++i)
        c.code(vec2(float(x + pad), float(y + row * (i + 1) - s * 0.2)), in.lines[i], s,
               text_colour);
}

void draw_banner(Canvas& c, const Theme& t, const Stage& stage, const std::string& text) {
    const double s = t.body(), pad = s * 0.5;
    const auto lines = wrap(c, text, s, stage.size.x - 4 * pad);
    const double h = lines.size() * s * 1.4 + 2 * pad;
    c.fill_rect(stage.at, vec2(stage.size.x, float(h)), warning_colour, 0.95);
    TextBox box(c, stage.at, vec2(stage.size.x, float(h)));
    double y = stage.at.y + pad;
    for (const auto& l : lines) {
        y += s * 1.4;
        c.text(vec2(float(stage.at.x + 2 * pad), float(y - s * 0.3)), l, s, vec3(1.0f),
               Canvas::Align::left, true);
    }
}

std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, s < 10 ? "%.1f s" : "%.0f s", s);
    return buf;
}

bool describe_jobs(std::string& hud, std::string& banner) {
    bool alarm = false;
    for (const JobStatus& j : job_statuses()) {
        if (!j.error.empty()) {
            banner = j.error;
            continue;
        }
        // Only the student's code, and only far longer than the engine's work on the same
        // input (JobStatus::alarm): the engine's own work, however heavy, is progress.
        if (!j.info.task.empty() && j.alarm()) {
            alarm = true;
            banner = "your code (" + j.info.task + ") has not returned for " +
                     seconds_text(j.student_s) + ": " + j.info.what +
                     (j.cancelled ? ". Look for a loop that never ends; Esc quits."
                                  : ". It is still running; keys work meanwhile.");
        }
        if (j.seconds < 0.15 && !j.cancelled) continue;  // quick work needs no words
        std::string line = j.info.what;
        if (j.fraction > 0) line += " " + std::to_string(int(j.fraction * 100)) + "%";
        if (j.passes > 1)
            line +=
                " (pass " + std::to_string(j.pass + 1) + " of " + std::to_string(j.passes) + ")";
        hud += (hud.empty() ? "" : "   |   ") + line;
    }
    return alarm;
}

}  // namespace window_detail

using namespace window_detail;

void draw_hud(Canvas& canvas, const std::string& hud) {
    draw_hud_bar(canvas, theme_for({canvas.width(), canvas.height()}, false), hud, "");
}

void draw_help(Canvas& canvas, const std::string& title, const std::vector<std::string>& lines) {
    draw_help_with(canvas, theme_for({canvas.width(), canvas.height()}, false), title, lines);
}

}  // namespace kit
