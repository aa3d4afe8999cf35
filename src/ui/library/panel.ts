/**
 * The Genomes tab: the library list (shipped, saved, shared, trained), which
 * genome drives each controller, and the file actions (upload, drop, download,
 * share link, save, delete). Every failure is shown and leaves the library and
 * the running controllers as they were.
 */
import { SLOTS, slotForTask, type ControllerSlots, type Slot } from '../controllers.js';
import { errorText, toast } from '../toast.js';
import { acceptDrops, downloadGenome, readGenomeFile } from './files.js';
import { shareUrl } from './share.js';
import type { GenomeLibrary, LibraryEntry } from './store.js';

export class LibraryPanel {
  private readonly list = document.createElement('ul');
  private readonly slotsEl = document.createElement('div');
  readonly upload = document.createElement('input');
  private readonly shareBox = document.createElement('input');
  /** The last share link made (shown, copied when the clipboard allows). */
  lastShareUrl = '';

  constructor(root: HTMLElement, private readonly library: GenomeLibrary, private readonly slots: ControllerSlots) {
    this.list.className = 'library';
    this.list.style.cssText = 'list-style:none;margin:0;padding:0';
    this.upload.type = 'file';
    this.upload.accept = 'application/json,.json';
    this.upload.multiple = true;
    this.upload.hidden = true;
    this.upload.id = 'genome-upload';
    this.upload.addEventListener('change', () => { void this.addFiles([...(this.upload.files ?? [])]); this.upload.value = ''; });
    const uploadBtn = button('Upload JSON…', () => this.upload.click());
    uploadBtn.dataset.action = 'upload';
    const head = document.createElement('div');
    head.className = 'cols';
    head.append(uploadBtn, span('muted', 'or drop a genome file anywhere on the page'));
    const left = document.createElement('div');
    this.shareBox.readOnly = true;
    this.shareBox.hidden = true;
    this.shareBox.id = 'share-link';
    this.shareBox.style.width = '100%';
    left.append(head, this.list, this.shareBox, this.upload);
    const right = document.createElement('div');
    right.append(span('muted', 'Controllers in the live world'), this.slotsEl);
    const cols = document.createElement('div');
    cols.className = 'cols';
    cols.append(left, right);
    root.append(cols);
    acceptDrops(document.getElementById('drop-hint')!, (files) => void this.addFiles(files));
    library.onChange(() => this.render());
    slots.onChange(() => this.render());
    this.render();
  }

  /** Validates and saves each file; a bad one shows an error and adds nothing. */
  async addFiles(files: File[]): Promise<LibraryEntry[]> {
    const added: LibraryEntry[] = [];
    for (const f of files) {
      try {
        const file = await readGenomeFile(f);
        added.push(await this.library.save(f.name.replace(/\.json$/i, ''), file));
        toast(`Added ${f.name} (${file.task}) to the library`);
      } catch (err) {
        toast(errorText(err), 'error');
      }
    }
    return added;
  }

  async share(entry: LibraryEntry): Promise<string> {
    const url = shareUrl(await this.library.file(entry.id));
    this.lastShareUrl = url;
    this.shareBox.value = url;
    this.shareBox.hidden = false;
    this.shareBox.select();
    try {
      await navigator.clipboard.writeText(url);
      toast(`Share link for ${entry.name} copied (${url.length} characters)`);
    } catch {
      // No clipboard permission (e.g. an insecure origin): the link stays selected in the box.
      toast(`Share link for ${entry.name} is in the box below the list; copy it from there`);
    }
    return url;
  }

  private async use(slot: Slot, id: string | null): Promise<void> {
    try {
      await this.slots.assign({ [slot]: id }, slot);
    } catch (err) {
      toast(`Could not load that controller: ${errorText(err)}`, 'error');
    }
  }

  private render(): void {
    this.list.replaceChildren(...this.library.entries.map((e) => this.row(e)));
    this.slotsEl.replaceChildren(...SLOTS.map((slot) => {
      const row = document.createElement('div');
      row.className = 'slot-row';
      const select = document.createElement('select');
      select.dataset.slot = slot;
      select.append(new Option(this.slots.holdsRest(slot) ? '(rest pose)' : '(none)', ''));
      for (const e of this.library.entries) select.append(new Option(`${e.name} [${e.task}]`, e.id, false, this.slots.get(slot) === e.id));
      select.addEventListener('change', () => void this.use(slot, select.value || null));
      row.append(span('', slot), select);
      return row;
    }));
  }

  private row(e: LibraryEntry): HTMLLIElement {
    const li = document.createElement('li');
    li.dataset.id = e.id;
    li.dataset.source = e.source;
    if (SLOTS.some((s) => this.slots.get(s) === e.id)) li.classList.add('current');
    const fit = Number.isFinite(e.fitness) ? ` · fitness ${e.fitness.toFixed(2)}` : '';
    li.append(span('name', e.name), span('muted', `${e.task} · ${e.source}${fit}`));
    li.title = e.description;
    const slot = slotForTask(e.task); // (a tandem task's stander drives the stand slot)
    if (slot) li.append(button(`drive as ${slot}`, () => void this.use(slot, e.id)));
    li.append(button('download', async () => downloadGenome(await this.library.file(e.id), e.name)));
    li.append(button('share link', () => void this.share(e)));
    if (e.source === 'shared' || e.source === 'trained') {
      li.append(button('save', async () => {
        try { await this.library.save(e.name, await this.library.file(e.id)); toast(`Saved ${e.name}`); } catch (err) { toast(errorText(err), 'error'); }
      }));
    }
    if (e.source === 'saved') li.append(button('delete', () => void this.library.remove(e.id)));
    return li;
  }
}

function button(label: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.className = 'small';
  b.textContent = label;
  b.addEventListener('click', onClick);
  return b;
}

function span(cls: string, text: string): HTMLSpanElement {
  const s = document.createElement('span');
  s.className = cls;
  s.textContent = text;
  return s;
}
