// Loads the file module (jointlab-files.js and its wasm, built by Trunk
// beside the app) on the first call that needs it, and calls it. Relative
// to the page, so the app works from any sub-path of a site.
let loading = null;

function load() {
  loading ??= (async () => {
    const base = document.baseURI;
    const module = await import(new URL('jointlab-files.js', base).href);
    await module.default({ module_or_path: new URL('jointlab-files_bg.wasm', base) });
    return module;
  })().catch((error) => {
    loading = null; // the next call tries again (offline, say)
    throw new Error(`the file module did not load (${error?.message ?? error})`);
  });
  return loading;
}

/** The module's function `name` called with `args`; what it returns or throws. */
export async function callFileModule(name, args) {
  const module = await load();
  return module[name](...args);
}
