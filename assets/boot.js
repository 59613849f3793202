// Starts the app (the wasm module Trunk built) and the service worker that
// keeps it working offline. A separate file, not an inline script, so the
// Content-Security-Policy can forbid inline scripts altogether.
import init from './jointlab-app.js';

const started = init({ module_or_path: './jointlab-app_bg.wasm' });

// Offline: the service worker caches the app shell, the wasm and the
// file module. It registers once the app has started, so its downloads
// never compete with the first load. A new version installs in the
// background and waits; the app shows "update available" and applies it
// only when asked (never during a recording).
if ('serviceWorker' in navigator) {
  started.then(() => navigator.serviceWorker.register('./sw.js').then((registration) => {
    const announce = () => {
      if (registration.waiting && navigator.serviceWorker.controller) {
        window.dispatchEvent(new Event('jointlab-update-available'));
      }
    };
    announce();
    registration.addEventListener('updatefound', () => {
      registration.installing?.addEventListener('statechange', announce);
    });
    window.__jointlabApplyUpdate = () => {
      if (!registration.waiting) return;
      navigator.serviceWorker.addEventListener('controllerchange', () => location.reload(), { once: true });
      registration.waiting.postMessage('skip-waiting');
    };
  }).catch((error) => console.warn('offline mode unavailable:', error)));
}
