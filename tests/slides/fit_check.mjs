// The slide check: every deck (slides/build/NN-*.html) opened in Debian's headless chromium at
// 1280x720, each slide measured from the DOM (not a screenshot diff):
//   - no element past its slide's content box (the slide minus its padding), and no element
//     that clips its own content (code cut on the right of a <pre>, a table past its cell);
//   - each figure's smallest text, as projected: the text size the figure was drawn with (the
//     kit writes it into the PNG, tEXt "labkit:min-text-px") times the scale at which the
//     slide shows the figure, at least 18 px;
//   - presenter notes and at least one animation (an animated PNG of two frames or more) in
//     every deck, and the presenter view (N) showing a slide's notes and moving with the deck.
// Usage: node fit_check.mjs DECK_DIR [SCREENSHOT_DIR]
//   DECK_DIR         slides/build (every NN-*.html in it)
//   SCREENSHOT_DIR   when given: one PNG per slide, DECK-SS.png, to look at
// Prints one line per problem (deck, slide number, element, by how much) and a table per deck;
// exits 1 on any problem. Slide numbers are the deck's own (#N in its address).
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";

const [deckDir, shotDir] = process.argv.slice(2).filter((a) => !a.startsWith("--"));
if (!deckDir) {
  console.error("usage: node fit_check.mjs DECK_DIR [SCREENSHOT_DIR]");
  process.exit(2);
}
const width = 1280, height = 720, minProjectedPx = 18, tolerancePx = 1;
const decks = fs.readdirSync(deckDir).filter((f) => /^\d\d-.*\.html$/.test(f)).sort();
if (decks.length === 0) {
  console.error(`slide check: no decks (NN-*.html) in ${deckDir}: run ./labkit slides first`);
  process.exit(2);
}
if (shotDir) fs.mkdirSync(shotDir, { recursive: true });

// In the page: measures every slide. Returns {slides: [{n, title, problems, figures}], notes,
// animations}. A problem is {what, by}; a figure {name, textPx, scale, projected}.
function measure([tolerance]) {
  // PNG chunks of an inlined image: its tEXt entries and its frames (acTL; 1 when still).
  function pngInfo(src) {
    const m = /^data:image\/png;base64,(.*)$/.exec(src);
    if (!m) return null;
    const bin = atob(m[1].slice(0, 4096));  // the metadata chunks come before the image data
    const text = {};
    let frames = 1;
    for (let at = 8; at + 8 <= bin.length;) {
      const len = ((bin.charCodeAt(at) << 24) | (bin.charCodeAt(at + 1) << 16) |
                   (bin.charCodeAt(at + 2) << 8) | bin.charCodeAt(at + 3)) >>> 0;
      const type = bin.slice(at + 4, at + 8);
      if (type === "acTL") frames = ((bin.charCodeAt(at + 8) << 24) | (bin.charCodeAt(at + 9) << 16) |
                                     (bin.charCodeAt(at + 10) << 8) | bin.charCodeAt(at + 11)) >>> 0;
      if (type === "tEXt" && at + 8 + len <= bin.length) {
        const body = bin.slice(at + 8, at + 8 + len), zero = body.indexOf("\0");
        text[body.slice(0, zero)] = body.slice(zero + 1);
      }
      if (type === "IDAT") break;
      at += 12 + len;
    }
    return { text, frames };
  }
  function describe(el) {
    let s = el.tagName.toLowerCase();
    if (el.tagName === "IMG") {
      const alt = el.getAttribute("alt") || "";
      return `img "${alt.slice(0, 40)}${alt.length > 40 ? "…" : ""}"`;
    }
    if (el.className && typeof el.className === "string") s += "." + el.className.split(" ")[0];
    const text = (el.textContent || "").trim().replace(/\s+/g, " ");
    return text ? `${s} "${text.slice(0, 40)}${text.length > 40 ? "…" : ""}"` : s;
  }
  const sections = [...document.querySelectorAll("body > section")];
  const out = { slides: [], notes: 0, animations: 0 };
  sections.forEach((sec, i) => {
    const r = sec.getBoundingClientRect();
    const k = r.width / sec.offsetWidth;  // the deck's own scale (1 at 1280x720)
    const cs = getComputedStyle(sec);
    const box = { left: r.left + parseFloat(cs.paddingLeft) * k,
                  right: r.right - parseFloat(cs.paddingRight) * k,
                  top: r.top + parseFloat(cs.paddingTop) * k,
                  bottom: r.bottom - parseFloat(cs.paddingBottom) * k };
    const h1 = sec.querySelector("h1");
    const slide = { n: i + 1, title: h1 ? h1.textContent.trim() : "", problems: [], figures: [] };
    if (sec.querySelector("[role='note']")) out.notes++;
    const seen = new Set();
    const report = (el, what, by) => {
      const key = describe(el) + what;
      if (by > tolerance && !seen.has(key)) {
        seen.add(key);
        slide.problems.push({ what: `${describe(el)} ${what} by ${Math.round(by)} px`, by, kind: "overflow" });
      }
    };
    for (const el of sec.querySelectorAll("*")) {
      if (el.closest("[role='note']")) continue;
      const e = el.getBoundingClientRect();
      if (e.width === 0 && e.height === 0) continue;
      // Inside a .crop (a part of a figure shown on purpose) only the crop's own box counts.
      const crop = el.parentElement && el.parentElement.closest(".crop");
      if (!crop) {
        report(el, "past the right edge", (e.right - box.right) / k);
        report(el, "past the bottom", (e.bottom - box.bottom) / k);
        report(el, "past the left edge", (box.left - e.left) / k);
        report(el, "past the top", (box.top - e.top) / k);
      }
      const st = getComputedStyle(el);
      const clips = /hidden|clip/.test(st.overflowX + st.overflowY) && !el.classList.contains("crop");
      if (clips) {
        report(el, "cuts its content on the right", el.scrollWidth - el.clientWidth);
        report(el, "cuts its content at the bottom", el.scrollHeight - el.clientHeight);
      }
      if (el.tagName === "IMG") {
        const info = pngInfo(el.currentSrc || el.src);
        if (info && info.frames > 1) out.animations++;
        const name = el.getAttribute("alt") || "(no alt)";
        const scale = e.width / k / el.naturalWidth;
        const px = info ? info.text["labkit:min-text-px"] : undefined;
        if (px === undefined) {
          slide.problems.push({ what: `img "${name.slice(0, 40)}" does not say its text size ` +
                                      "(no labkit:min-text-px: not a figure made by the kit)", by: 0, kind: "text" });
        } else if (px !== "none") {
          const projected = parseFloat(px) * scale;
          slide.figures.push({ name, textPx: parseFloat(px), scale, projected });
          if (projected < 18 - 0.05)
            slide.problems.push({ what: `img "${name.slice(0, 40)}": text ${px} px shown at ` +
                                        `${scale.toFixed(2)} is ${projected.toFixed(1)} px (< 18)`, by: 18 - projected, kind: "text" });
        }
      }
    }
    out.slides.push(slide);
  });
  return out;
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1,
                                           offline: true });
// Nothing may come from the network: any request that is not the deck itself fails the check.
const external = [];
await context.route("**/*", (route) => {
  const url = route.request().url();
  if (url.startsWith("file:") || url.startsWith("data:")) return route.continue();
  external.push(url);
  return route.abort();
});
let problems = 0;
const rows = [];
try {
  for (const deck of decks) {
    const page = await context.newPage();
    const file = path.resolve(deckDir, deck);
    await page.goto("file://" + file);
    await page.evaluate(() => Promise.all([...document.images].map((img) => img.decode().catch(() => {}))));
    await page.evaluate(() => document.fonts.ready);
    const m = await page.evaluate(measure, [tolerancePx]);
    const name = deck.replace(/\.html$/, "");
    let over = 0, overSlides = 0, small = 0, minProjected = Infinity;
    for (const s of m.slides) {
      for (const p of s.problems) {
        console.log(`${name} slide ${s.n} "${s.title}": ${p.what}`);
        if (p.kind === "overflow") over++; else small++;
      }
      if (s.problems.some((p) => p.kind === "overflow")) overSlides++;
      for (const f of s.figures) minProjected = Math.min(minProjected, f.projected);
    }
    const bad = [];
    if (m.notes === 0) bad.push("no presenter notes (::: notes)");
    if (m.animations === 0) bad.push("no animation (an animated PNG made by --record FILE.png)");
    for (const b of bad) console.log(`${name}: ${b}`);
    problems += over + small + bad.length;
    const kb = Math.round(fs.statSync(file).size / 1024);
    rows.push([name, m.slides.length, overSlides, over, small, Number.isFinite(minProjected) ? minProjected.toFixed(1) : "-",
               m.notes, m.animations, kb]);
    if (shotDir) {
      for (const s of m.slides) {
        await page.evaluate((n) => { window.location.hash = "#" + n + ".0"; }, s.n);
        await page.waitForTimeout(350);  // the slide transition
        await page.screenshot({ path: path.join(shotDir, `${name}-${String(s.n).padStart(2, "0")}.png`) });
      }
    }
    await page.close();
  }
  // The presenter view (slides/presenter.html), once: N opens it on the slide shown, with that
  // slide's notes, and either window moves the other.
  const deck = decks.find((d) => !d.includes(".student")) || decks[0];
  const page = await context.newPage();
  await page.goto("file://" + path.resolve(deckDir, deck));
  const withNotes = await page.evaluate(() => {
    const all = [...document.querySelectorAll("body > section")];
    const i = all.findIndex((s, k) => k + 1 < all.length && s.querySelector("[role='note']"));
    return i < 0 ? null : { n: i + 1, text: all[i].querySelector("[role='note']").textContent.trim() };
  });
  let presenter = "no slide with notes";
  if (withNotes) {
    await page.evaluate((n) => { window.location.hash = "#" + n + ".0"; }, withNotes.n);
    await page.waitForTimeout(200);
    const [view] = await Promise.all([context.waitForEvent("page"), page.keyboard.press("n")]);
    await view.waitForLoadState("load");
    await view.waitForFunction(() => document.getElementById("presenter-notes").textContent.trim().length > 0,
                               null, { timeout: 5000 }).catch(() => {});
    const shown = (await view.evaluate(() => document.getElementById("presenter-notes").textContent)).trim();
    await page.keyboard.press("ArrowRight");
    await view.waitForFunction((n) => parseInt(location.hash.slice(1), 10) === n, withNotes.n + 1,
                               { timeout: 5000 }).catch(() => {});
    const followed = await view.evaluate(() => parseInt(location.hash.slice(1), 10));
    await view.keyboard.press("ArrowLeft");
    await page.waitForFunction((n) => parseInt(location.hash.slice(1), 10) === n, withNotes.n,
                               { timeout: 5000 }).catch(() => {});
    const led = await page.evaluate(() => parseInt(location.hash.slice(1), 10));
    presenter = shown !== withNotes.text ? `shows "${shown.slice(0, 40)}", not slide ${withNotes.n}'s notes`
              : followed !== withNotes.n + 1 ? `stays on slide ${followed} when the deck moves to ${withNotes.n + 1}`
              : led !== withNotes.n ? `the deck stays on slide ${led} when the presenter goes back to ${withNotes.n}`
              : "";
    await view.close();
  }
  await page.close();
  if (presenter) {
    console.log(`${deck.replace(/\.html$/, "")}: the presenter view (N) ${presenter}`);
    problems++;
  } else {
    console.log(`presenter view (N, ${deck}): the slide's notes, and the two windows move together`);
  }
} finally {
  await browser.close();
}
if (external.length) {
  console.log(`requests that are not the deck itself (a deck must work offline): ${external.slice(0, 5).join(" ")}`);
  problems += external.length;
}
console.log("\n| deck | slides | slides that overflow | overflowing elements | figures under 18 px | smallest figure text, projected (px) | slides with notes | animations | size (KB) |");
console.log("|---|---|---|---|---|---|---|---|---|");
for (const r of rows) console.log(`| ${r.join(" | ")} |`);
console.log(problems ? `\nslide check: ${problems} problem(s) (above)` : `\nslide check: ${decks.length} decks fit at ${width}x${height}`);
process.exit(problems ? 1 : 0);
