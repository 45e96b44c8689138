// Drives headless Debian Chromium against a running `kinetree view` page (playwright-core, no browser
// download): waits for the scene, moves two sliders, then breaks the watched URDF and waits for its
// diagnostic. Writes screenshots and a result.json into OUT; every step has a timeout.
// Usage: node viewer_e2e.js URL WATCHED_FILE BROKEN_FILE EXPECTED_TEXT OUT_DIR
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const [url, watched, broken, expected, out] = process.argv.slice(2);
const STEP = 20000;

async function settle(page, ms) {
  // two animation frames and a pause: the WebGL canvas has drawn what the server sent
  await page.waitForTimeout(ms);
  await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
}

async function main() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'kinetree-e2e-profile-'));
  const started = Date.now();
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 800 },
    timeout: STEP,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const result = { url };
  try {
    const page = context.pages()[0] || await context.newPage();
    page.setDefaultTimeout(STEP);
    const t0 = Date.now();
    await page.goto(url, { timeout: STEP, waitUntil: 'commit' });
    const lap = (what) => { result[`${what}_ms`] = Date.now() - t0; };
    await page.waitForSelector('canvas');
    lap('canvas');
    await page.getByText('urdf_exercise').first().waitFor();
    lap('title');
    await page.waitForSelector('[role=slider]');
    result.page_ready_ms = Date.now() - t0;
    await page.waitForFunction(() => document.title.startsWith('kinetree'));
    result.title = await page.title();
    // viser's notice about software WebGL (SwiftShader) would cover the picture
    for (const button of await page.$$('.mantine-Notification-closeButton')) await button.click();
    await settle(page, 1500);
    await page.screenshot({ path: path.join(out, 'before.png') });
    result.readout_before = await page.locator('pre, code').allInnerTexts();

    const thumbs = page.locator('[role=slider]');
    result.slider_before = await thumbs.nth(0).getAttribute('aria-valuenow');
    await thumbs.nth(0).focus();
    await page.keyboard.press('End');                       // slide_y to its upper limit (1 m)
    const numbers = page.locator('.mantine-NumberInput-input, input[inputmode=decimal], input[inputmode=numeric]');
    const tilt = numbers.nth(2);                            // tilt_x through its number box
    await tilt.fill('0.9');
    await tilt.press('Enter');
    await page.waitForFunction(() => document.querySelector('[role=slider]').getAttribute('aria-valuenow') !== '0');
    result.slider_after = await thumbs.nth(0).getAttribute('aria-valuenow');
    await page.getByText('(0.000, 0.000, 1.750) m').waitFor({ state: 'detached' });
    await settle(page, 1500);
    await page.screenshot({ path: path.join(out, 'after.png') });
    result.readout_after = await page.locator('pre, code').allInnerTexts();

    fs.copyFileSync(broken, watched);                       // a broken edit, saved
    const t1 = Date.now();
    await page.getByText(expected, { exact: false }).first().waitFor();
    result.diagnostic_ms = Date.now() - t1;
    await settle(page, 500);
    await page.screenshot({ path: path.join(out, 'broken.png') });
    result.text = await page.evaluate(() => document.body.innerText);
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  result.total_ms = Date.now() - started;
  fs.writeFileSync(path.join(out, 'result.json'), JSON.stringify(result, null, 2));
  console.log(JSON.stringify({ ok: true, total_ms: result.total_ms }));
}

const watchdog = setTimeout(() => { console.error('e2e: watchdog timeout (120 s)'); process.exit(3); }, 120000);
main().then(() => { clearTimeout(watchdog); }, (e) => { console.error(e && e.stack || e); process.exit(1); });
