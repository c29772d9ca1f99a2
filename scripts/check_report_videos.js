// Part of scripts/check-report: opens a report in headless Chromium (through playwright-core
// and the system's Chromium) and checks its videos as a person would meet them:
//   1. every video listed beside a map (a[data-duration]) loads, has the duration that was
//      rendered (within 0.1 s) and plays (its currentTime moves);
//   2. clicking a filled cell of each clickable map plays that cell's video in the player
//      beside the map and shows the cell's numbers.
// Usage: node check_report_videos.js PAGE.html BROWSER SCREENSHOT.png
// Prints one line "OK <videos> <maps>" or "FAIL <reason>".
const path = require('path');
const { chromium } = require('playwright-core');

async function main() {
  const [page_file, browser_path, shot] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath: browser_path,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--autoplay-policy=no-user-gesture-required'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    const external = [];
    page.on('request', (r) => {
      if (!r.url().startsWith('file://')) external.push(r.url());
    });
    await page.goto('file://' + path.resolve(page_file), { waitUntil: 'load' });

    const listed = await page.$$eval('a[data-duration]', (as) =>
      as.map((a) => ({ href: a.getAttribute('href'), duration: parseFloat(a.dataset.duration) })));
    for (const v of listed) {
      const got = await page.evaluate(async (v) => {
        const video = document.createElement('video');
        video.muted = true;
        video.preload = 'auto';
        const loaded = new Promise((ok, fail) => {
          video.addEventListener('loadedmetadata', ok, { once: true });
          video.addEventListener('error', () => fail(new Error('cannot load')), { once: true });
        });
        video.src = v.href;
        try {
          await loaded;
        } catch (e) {
          return { error: e.message };
        }
        const duration = video.duration;
        await video.play();
        const start = performance.now();
        while (video.currentTime < 0.2 && performance.now() - start < 10000) {
          await new Promise((r) => setTimeout(r, 50));
        }
        const played = video.currentTime;
        video.pause();
        return { duration, played, width: video.videoWidth, height: video.videoHeight };
      }, v);
      if (got.error) throw new Error(`${v.href}: ${got.error}`);
      if (!(Math.abs(got.duration - v.duration) <= 0.1)) {
        throw new Error(`${v.href}: duration ${got.duration} s, rendered ${v.duration} s`);
      }
      if (!(got.played >= 0.2)) throw new Error(`${v.href}: does not play (currentTime ${got.played})`);
    }

    const players = await page.$$('.map-player');
    for (const box of players) {
      const cell = await box.$('a.cell');
      if (!cell) throw new Error('a clickable map without cells');
      const href = await cell.getAttribute('href');
      const number = await cell.getAttribute('data-cell');
      await cell.scrollIntoViewIfNeeded();
      await cell.click();
      const state = await box.$eval('video', async (video) => {
        const start = performance.now();
        while (video.currentTime < 0.2 && performance.now() - start < 10000) {
          await new Promise((r) => setTimeout(r, 50));
        }
        return { src: video.currentSrc, time: video.currentTime, paused: video.paused,
          visible: video.getBoundingClientRect().width > 0 };
      });
      const text = await box.$eval('.elite', (p) => p.textContent);
      if (!state.src.endsWith(href)) throw new Error(`clicking cell ${number} loaded ${state.src}, not ${href}`);
      if (!(state.time >= 0.2) || state.paused || !state.visible) {
        throw new Error(`clicking cell ${number}: its video does not play (${JSON.stringify(state)})`);
      }
      if (!text.includes(`cell ${number}`)) throw new Error(`clicking cell ${number} shows "${text}"`);
      if (players.indexOf(box) === 0 && shot) await box.screenshot({ path: shot });
    }
    if (external.length) throw new Error(`the page fetched ${external[0]}`);
    console.log(`OK ${listed.length} ${players.length}`);
  } finally {
    await browser.close();
  }
}

main().catch((e) => {
  console.log(`FAIL ${e.message.split('\n')[0]}`);
  process.exit(0);
});
