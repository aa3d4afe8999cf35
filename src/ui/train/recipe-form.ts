/**
 * The Train tab's recipe settings: which recipe (the shipped ones listed in public/recipes/index.json,
 * or a recipe file the user uploads: "custom recipe"), the seed, the evaluation workers and an
 * optional population override for quick tries. Every recipe is checked by parseRecipe when it is
 * read, so a bad file is refused at once with the field named, and nothing changes.
 */
import { parseRecipe, recipePopulations, type Recipe } from '../../evolve/train/recipe.js';
import { recipeLeadPaths } from '../../evolve/train/recipe-leads.js';
import { MAX_TRAIN_WORKERS } from '../../workers/train-protocol.js';
import type { RecipeSettings } from './session.js';
import { defaultWorkerCount } from './pool.js';
import { errorText, toast } from '../toast.js';

/** The recipe a Train tab run starts with: walker_checked, 3 of 3 seeds to a walker from scratch within 30 minutes in session 20's time-to-walker bench (walker_upright and walker_restart: 2 of 3). */
export const DEFAULT_RECIPE = 'walker_checked';
/** Far larger than any recipe: a bigger file is refused before it is read. */
const MAX_RECIPE_BYTES = 256 * 1024;

interface RecipeIndex { recipes: { file: string; name: string }[] }

function parseIndex(raw: unknown): RecipeIndex {
  const list = (raw as { recipes?: unknown } | null)?.recipes;
  if (!Array.isArray(list)) throw new Error('recipes/index.json: expected a "recipes" list');
  return {
    recipes: list.map((r, i) => {
      const { file, name } = (r ?? {}) as { file?: unknown; name?: unknown };
      if (typeof file !== 'string' || !/^[a-z0-9_-]+\.json$/.test(file) || typeof name !== 'string' || !name) throw new Error(`recipes/index.json: recipes.${i} needs a file (NAME.json) and a name`);
      return { file, name };
    }),
  };
}

/** Reads a user's recipe file and checks it; throws naming the file and the problem. */
export async function readRecipeFile(f: File): Promise<Recipe> {
  if (f.size > MAX_RECIPE_BYTES) throw new Error(`${f.name}: ${f.size} bytes is far larger than any recipe`);
  const text = await f.text();
  try {
    return parseRecipe(JSON.parse(text));
  } catch (err) {
    throw new Error(`${f.name} is not a usable recipe: ${(err as Error).message}`);
  }
}

export class RecipeForm {
  readonly el = document.createElement('div');
  readonly select = document.createElement('select');
  readonly upload = document.createElement('input');
  readonly seed = numberInput('recipe-seed', 0, 0xffffffff, '1');
  readonly workers = numberInput('recipe-workers', 1, Math.min(MAX_TRAIN_WORKERS, Math.max(1, navigator.hardwareConcurrency || 2)), String(defaultWorkerCount()));
  readonly population = numberInput('recipe-population', 4, 10000, '');
  private readonly about = document.createElement('div');
  /** Recipes by option value: shipped ones are fetched on first use, uploaded ones are kept as read. */
  private readonly recipes = new Map<string, Recipe>();
  private readonly shipped = new Map<string, string>();
  private customCount = 0;

  constructor(private readonly base = './recipes/') {
    this.el.className = 'cols train-form';
    this.el.id = 'recipe-form';
    this.select.id = 'recipe-select';
    this.select.addEventListener('change', () => void this.describe());
    this.upload.type = 'file';
    this.upload.accept = 'application/json,.json';
    this.upload.hidden = true;
    this.upload.id = 'recipe-upload';
    this.upload.addEventListener('change', () => { const f = this.upload.files?.[0]; this.upload.value = ''; if (f) void this.addFile(f); });
    const custom = document.createElement('button');
    custom.className = 'small';
    custom.textContent = 'Custom recipe…';
    custom.dataset.action = 'recipe-upload';
    custom.title = 'Load a recipe JSON file (the format of public/recipes/*.json)';
    custom.addEventListener('click', () => this.upload.click());
    this.population.placeholder = 'recipe\'s';
    this.population.title = 'Replaces the recipe\'s population for a quick try (recorded with the run); empty: the recipe\'s';
    this.about.className = 'muted';
    this.about.id = 'recipe-about';
    this.about.style.flexBasis = '100%';
    this.el.append(label('recipe', this.select), custom, this.upload, label('seed', this.seed), label('workers', this.workers), label('population', this.population), this.about);
  }

  /** Lists the shipped recipes (public/recipes/index.json) with the default one selected. */
  async init(): Promise<void> {
    try {
      const res = await fetch(`${this.base}index.json`);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      for (const r of parseIndex(await res.json()).recipes) {
        const value = `shipped:${r.name}`;
        this.shipped.set(value, this.base + r.file);
        this.select.append(new Option(r.name, value, r.name === DEFAULT_RECIPE, r.name === DEFAULT_RECIPE));
      }
    } catch (err) {
      toast(`Shipped recipes unavailable (${errorText(err)}); a custom recipe file still works`, 'error');
    }
    await this.describe();
  }

  /** The selected recipe, fetched and checked on first use. */
  async recipe(): Promise<Recipe> {
    const value = this.select.value;
    if (!value) throw new Error('choose a recipe first');
    const known = this.recipes.get(value);
    if (known) return known;
    const url = this.shipped.get(value);
    if (!url) throw new Error(`no recipe ${value}`);
    const res = await fetch(url);
    if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
    const recipe = parseRecipe(await res.json());
    this.recipes.set(value, recipe);
    return recipe;
  }

  /** The settings of a run, checked (seed, workers, population), with a clear error. */
  async settings(): Promise<RecipeSettings> {
    const recipe = await this.recipe();
    const seed = whole(this.seed, 'seed', 0, 0xffffffff);
    const workers = whole(this.workers, 'workers', 1, MAX_TRAIN_WORKERS);
    const population = this.population.value.trim() === '' ? undefined : whole(this.population, 'population', 4, 10000);
    const leads = await fetchLeads(recipe);
    return { recipe, seed, workers, ...(population !== undefined ? { population } : {}), ...(Object.keys(leads).length ? { leads } : {}) };
  }

  /** Reads an uploaded recipe; a good one is listed as "custom: NAME" and selected. */
  async addFile(f: File): Promise<void> {
    try {
      const recipe = await readRecipeFile(f);
      const value = `custom:${++this.customCount}`;
      this.recipes.set(value, recipe);
      this.select.append(new Option(`custom: ${recipe.name} (${f.name})`, value, true, true));
      this.select.value = value;
      await this.describe();
      toast(`Recipe ${recipe.name} loaded from ${f.name}`);
    } catch (err) {
      toast(errorText(err), 'error');
    }
  }

  enable(on: boolean): void {
    for (const el of this.el.querySelectorAll<HTMLInputElement | HTMLSelectElement | HTMLButtonElement>('input, select, button')) el.disabled = !on;
  }

  private async describe(): Promise<void> {
    try {
      const r = await this.recipe();
      this.population.placeholder = `recipe's: ${r.population}`;
      this.about.textContent = `${r.name}: ${recipePopulations(r).map((p) => p.task).join(' + ')}, population ${r.population}, ${r.stages.length} stages (${r.stages.map((s) => `${s.name} ${s.seconds} s`).join(', ')})`;
      this.about.title = r.description ?? '';
    } catch (err) {
      this.about.textContent = errorText(err);
    }
  }
}

/** The lead files a recipe names: paths under public/, the page's root (recipe-leads.ts), fetched as JSON. */
async function fetchLeads(recipe: Recipe): Promise<Record<string, unknown>> {
  const out: Record<string, unknown> = {};
  for (const path of recipeLeadPaths(recipe)) {
    const res = await fetch(`./${path}`);
    if (!res.ok) throw new Error(`recipe ${recipe.name}: lead file ${path}: HTTP ${res.status}`);
    try {
      out[path] = await res.json();
    } catch (err) {
      throw new Error(`recipe ${recipe.name}: lead file ${path}: not valid JSON: ${(err as Error).message}`);
    }
  }
  return out;
}

function numberInput(id: string, min: number, max: number, value: string): HTMLInputElement {
  const i = document.createElement('input');
  i.type = 'number';
  i.id = id;
  i.min = String(min);
  i.max = String(max);
  i.step = '1';
  i.value = value;
  i.style.width = '9em';
  return i;
}

function label(text: string, control: HTMLElement): HTMLLabelElement {
  const l = document.createElement('label');
  l.append(`${text} `, control);
  return l;
}

function whole(input: HTMLInputElement, what: string, lo: number, hi: number): number {
  const x = Number(input.value);
  if (input.value.trim() === '' || !Number.isInteger(x) || x < lo || x > hi) throw new Error(`${what} must be a whole number in [${lo}, ${hi}] (got "${input.value}")`);
  return x;
}
