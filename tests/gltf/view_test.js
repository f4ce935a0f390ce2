// Headless Chromium (Debian's chromium, driven by playwright-core; no browser download) opens a loco viewer page
// from file://, and checks: no console error and no page error; the page is ready and playing; in the perspective
// and in the top view, two screenshots 2 s apart differ where the walkers are (their canvas bounding boxes, which the
// page reports) and hardly anywhere else; pause stops the clock. Usage: node view_test.js PAGE.html OUT_DIR
// (the screenshots are written to OUT_DIR). Exits 1 on any failure.
'use strict';
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');
const { PNG } = require('pngjs');

function browser_path() {
    for (const p of [process.env.CHROMIUM, '/usr/lib/chromium/chromium', '/usr/bin/chromium']) if (p && fs.existsSync(p)) return p;
    throw new Error('chromium not found (Debian: apt-get install chromium), or set CHROMIUM');
}

// Changed pixels (any channel differs by more than 24) inside the rectangles and elsewhere below the toolbar.
function diff(a, b, rects, bar) {
    let inside = 0, inside_n = 0, outside = 0, outside_n = 0;
    for (let y = bar; y < a.height; y++)
        for (let x = 0; x < a.width; x++) {
            const o = 4 * (y * a.width + x);
            const changed = Math.abs(a.data[o] - b.data[o]) > 24 || Math.abs(a.data[o + 1] - b.data[o + 1]) > 24 ||
                            Math.abs(a.data[o + 2] - b.data[o + 2]) > 24;
            const inr = rects.some((r) => x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1);
            if (inr) { inside_n++; inside += changed; } else { outside_n++; outside += changed; }
        }
    return { inside, inside_n, outside, outside_n };
}

async function main() {
    const [page_path, out_dir] = process.argv.slice(2);
    if (!page_path || !out_dir) throw new Error('usage: node view_test.js PAGE.html OUT_DIR');
    fs.mkdirSync(out_dir, { recursive: true });
    const problems = [];
    const browser = await chromium.launch({ executablePath: browser_path(), args: ['--no-sandbox', '--disable-gpu'] });
    try {
        const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
        page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push('console ' + m.type() + ': ' + m.text()); });
        page.on('pageerror', (e) => problems.push('page error: ' + e.message));
        page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) problems.push('network request: ' + r.url()); });
        await page.goto('file://' + path.resolve(page_path));
        await page.waitForFunction(() => window.loco_viewer && (window.loco_viewer.ready || window.loco_viewer.error), null, { timeout: 30000 });
        const err = await page.evaluate(() => window.loco_viewer.error);
        if (err) throw new Error('the page failed: ' + err);
        const duration = await page.evaluate(() => window.loco_viewer.duration);
        const bar = await page.evaluate(() => Math.ceil(document.getElementById('view').getBoundingClientRect().top));
        for (const view of ['persp', 'top']) {
            if (view === 'top') await page.click('#top');
            await page.evaluate(() => window.loco_viewer.set_time(1.0));
            await page.waitForTimeout(300);
            const state = () => page.evaluate(() => ({ t: window.loco_viewer.time(), boxes: window.loco_viewer.walkers() }));
            // Two screenshots at least 2 s of animation apart; the walkers' boxes from just before and after each.
            const shots = [];
            const wall0 = Date.now();
            for (let k = 0; k < 2; k++) {
                if (k) await page.waitForFunction((t) => window.loco_viewer.time() >= t + 2, shots[0].after.t, { timeout: 10000 });
                const before = await state();
                const buf = await page.screenshot();
                const after = await state();
                fs.writeFileSync(path.join(out_dir, `view_${view}_${k}.png`), buf);
                shots.push({ png: PNG.sync.read(buf), before, after });
            }
            const wall = (Date.now() - wall0) / 1000, played = shots[1].after.t - shots[0].before.t;
            const rects = shots.flatMap((s) => s.before.boxes.concat(s.after.boxes))
                .map((r) => ({ x0: r.x0 - 12, y0: r.y0 - 30 + bar, x1: r.x1 + 12, y1: r.y1 + 12 + bar }));
            const d = diff(shots[0].png, shots[1].png, rects, bar);
            const fin = d.inside / Math.max(1, d.inside_n), fout = d.outside / Math.max(1, d.outside_n);
            console.log(`${view}: screenshots at t = ${shots[0].before.t.toFixed(2)} and ${shots[1].before.t.toFixed(2)} s ` +
                        `(of ${duration.toFixed(2)}; ${played.toFixed(2)} s played in ${wall.toFixed(2)} s); walkers ` +
                        `${shots[0].before.boxes.map((b) => b.name).join(', ')}; changed pixels: ${d.inside} of ${d.inside_n} ` +
                        `(${(100 * fin).toFixed(1)} %) where the walkers are, ${d.outside} of ${d.outside_n} (${(100 * fout).toFixed(3)} %) elsewhere`);
            if (!(played > 0.5 * wall && played < 1.5 * wall)) problems.push(`${view}: ${played} s played in ${wall} s`);
            if (shots[0].before.boxes.length < 1) problems.push(`${view}: no walker on the canvas`);
            if (!(d.inside > 300 && fin > 0.01 && fin > 20 * fout)) problems.push(`${view}: the screenshots hardly differ where the walkers are`);
            if (!(fout < 0.005)) problems.push(`${view}: the screenshots differ away from the walkers (${(100 * fout).toFixed(3)} %)`);
        }
        await page.click('#play');
        const p0 = await page.evaluate(() => window.loco_viewer.time());
        await page.waitForTimeout(500);
        const p1 = await page.evaluate(() => window.loco_viewer.time());
        if (p1 !== p0) problems.push(`pause: the clock moved from ${p0} to ${p1}`);
    } finally {
        await browser.close();
    }
    for (const p of problems) console.log('FAIL ' + p);
    console.log(`viewer: ${problems.length ? 0 : 1} passed, ${problems.length ? 1 : 0} failed`);
    return problems.length ? 1 : 0;
}

main().then((rc) => process.exit(rc), (e) => { console.error(e); process.exit(1); });
