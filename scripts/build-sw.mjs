// Trunk post-build hook: writes sw.js into the build from
// assets/sw.template.js, with the list of every built file and a version
// that changes whenever any of them does (so browsers see the update).
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, writeFileSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';

const dir = process.env.TRUNK_STAGING_DIR;
if (!dir) throw new Error('build-sw.mjs runs as a Trunk post_build hook (TRUNK_STAGING_DIR unset)');

const files = [];
(function walk(folder) {
  for (const name of readdirSync(folder).sort()) {
    const path = join(folder, name);
    if (statSync(path).isDirectory()) walk(path);
    else if (name !== 'sw.js' && name !== 'sw.template.js') files.push(path);
  }
})(dir);

const hash = createHash('sha256');
for (const f of files) hash.update(relative(dir, f)).update(readFileSync(f));
const version = hash.digest('hex').slice(0, 16);
const assets = ['./', ...files.map((f) => './' + relative(dir, f).split('\\').join('/'))];
const template = readFileSync(new URL('../assets/sw.template.js', import.meta.url), 'utf8');
writeFileSync(join(dir, 'sw.js'), template.replace('__VERSION__', version).replace('__ASSETS__', JSON.stringify(assets, null, 2)));
console.log(`sw.js: version ${version}, ${assets.length} files`);
