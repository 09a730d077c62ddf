/**
 * DOM side of the page: the status line, messages, the run settings form, Table 2, the
 * skeleton picker and the fitness chart (chart.ts).
 */
import type { GenerationRecord, StrategyName } from '../core/search';
import type { RunSettings } from '../core/run';
import { FitnessChart } from './chart';
import { GenePanel } from './genePanel';
import type { SettingProblem } from './pageSettings';
import { RUN_SETTING_NAMES } from './pageSettings';
import { PAGE_SETTING_SPECS } from '../core/run';
import { STRATEGY_DESCRIPTIONS } from '../core/search';

const $ = <T extends HTMLElement>(selector: string) => document.querySelector(selector) as T;

/**
 * The run settings panel's fields, one per setting spec with a page label (the specs are the
 * one declaration of every setting): a select for a choice, an input with suggestions for a
 * count or "all", a numeric input otherwise. Names are the URL parameters'.
 */
function buildRunFields(container: HTMLElement): void {
  for (const spec of PAGE_SETTING_SPECS) {
    const label = document.createElement('label');
    label.append(`${spec.label} `);
    const v = spec.value;
    let field: HTMLInputElement | HTMLSelectElement;
    if (v.kind === 'choice') {
      field = document.createElement('select');
      for (const o of v.options) field.append(new Option(o.label, o.value));
    } else {
      field = document.createElement('input');
      field.inputMode = v.kind === 'decimal' ? 'decimal' : 'numeric';
      if (v.kind === 'count-or-all') {
        const list = document.createElement('datalist');
        list.id = `${spec.name}-options`;
        list.append(new Option('', 'all'), new Option('', String(v.min)));
        field.setAttribute('list', list.id);
        label.append(field, list);
      }
    }
    field.name = spec.name;
    field.setAttribute('aria-describedby', 'settings-problems');
    if (!field.parentElement) label.append(field);
    container.append(label);
  }
}

export class StandupUi {
  readonly status = $<HTMLParagraphElement>('#status');
  readonly messages = $<HTMLDivElement>('#messages');
  readonly banner = $<HTMLDivElement>('#banner');
  readonly form = $<HTMLFormElement>('#settings');
  readonly pauseButton = $<HTMLButtonElement>('#pause');
  readonly stepButton = $<HTMLButtonElement>('#step');
  readonly resetButton = $<HTMLButtonElement>('#reset');
  readonly speed = $<HTMLSelectElement>('#speed');
  readonly skipStill = $<HTMLInputElement>('#skip-still');
  readonly picker = $<HTMLSelectElement>('#skeleton-picker');
  readonly genes = new GenePanel();
  readonly tbody = $<HTMLTableSectionElement>('#table2 tbody');
  private readonly problems = $<HTMLParagraphElement>('#settings-problems');
  private readonly table2Meaning = $<HTMLParagraphElement>('#table2-meaning');
  private readonly chart = new FitnessChart(
    $('#chart'),
    $('#chart-figure'),
    $<HTMLTableSectionElement>('#chart-table tbody'),
    $<HTMLInputElement>('#show-sigma'),
  );

  constructor() {
    buildRunFields($<HTMLDivElement>('#settings-fields'));
  }

  showMessage(text: string, kind: 'warning' | 'error' = 'warning'): void {
    const p = document.createElement('p');
    p.className = kind;
    p.textContent = text;
    this.messages.appendChild(p);
  }

  clearMessages(): void {
    this.messages.replaceChildren();
  }

  /** Shows a run's settings in the form, replacing what was typed, with no field marked. */
  fillRunForm(run: RunSettings): void {
    for (const spec of PAGE_SETTING_SPECS) {
      const el = this.field(spec.name);
      el.value = String(run[spec.key]);
      el.removeAttribute('aria-invalid');
    }
    this.problems.textContent = '';
  }

  formValue(name: string): string | null {
    const el = this.form.elements.namedItem(name) as HTMLInputElement | HTMLSelectElement | null;
    return el ? el.value.trim() : null;
  }

  /**
   * Marks the fields with a bad value and says what is wrong; what was typed stays. The first
   * bad field gets the focus.
   */
  showProblems(problems: readonly SettingProblem[]): void {
    for (const name of RUN_SETTING_NAMES) this.field(name).removeAttribute('aria-invalid');
    for (const p of problems) this.field(p.name).setAttribute('aria-invalid', 'true');
    this.problems.textContent = problems.length ? `Not applied, nothing changed: ${problems.map((p) => p.message).join('; ')}.` : '';
    if (problems[0]) this.field(problems[0].name).focus();
  }

  private field(name: string): HTMLInputElement | HTMLSelectElement {
    return this.form.elements.namedItem(name) as HTMLInputElement | HTMLSelectElement;
  }

  /** Empties Table 2, the chart and the picker for a new run; says how Table 2 reads for its optimiser. */
  /**
   * Whether the exports may start with the stored intro: it ends in the floor-sit's pose, so a
   * task that starts elsewhere has none (the box is then unticked and disabled, saying why).
   */
  setIntroAvailable(available: boolean): void {
    const box = document.querySelector('#export-intro') as HTMLInputElement;
    box.disabled = !available;
    if (!available) box.checked = false;
    box.parentElement!.title = available ? '' : 'this task starts where it settles: the stored intro ends in the floor-sit pose';
  }

  reset(populationSize: number, strategy: StrategyName): void {
    this.table2Meaning.textContent = STRATEGY_DESCRIPTIONS[strategy].table2;
    this.tbody.replaceChildren();
    this.banner.hidden = true;
    this.chart.reset(populationSize);
    const options = [new Option('the best of the last generation', '')];
    for (let i = 1; i <= populationSize; i++) options.push(new Option(`skeleton ${i}`, String(i)));
    this.picker.replaceChildren(...options);
    this.genes.clear();
  }

  addGeneration(r: GenerationRecord): void {
    this.tbody.querySelector('tr.current')?.classList.remove('current');
    const tr = document.createElement('tr');
    tr.className = 'current';
    tr.dataset.generation = String(r.generation);
    // In the Tab order: Enter or Space replays it (main.ts).
    tr.tabIndex = 0;
    tr.title = `Replay generation ${r.generation}`;
    // Lists joined with a space after each comma, so that a long one wraps.
    for (const text of [
      r.generation,
      r.best,
      r.replaced.join(', ') || '–',
      r.passed.join(', ') || '–',
      `${r.standing}/${r.fitness.length}`,
    ]) {
      const td = document.createElement('td');
      td.textContent = String(text);
      tr.appendChild(td);
    }
    // Follow the newest row inside the table only (scrollIntoView would also scroll the side
    // panel), and only if the reader was already at the bottom rather than reading older rows.
    const wrap = this.tbody.closest('#table-wrap') as HTMLElement;
    const atBottom = wrap.scrollHeight - wrap.scrollTop - wrap.clientHeight < 40;
    this.tbody.appendChild(tr);
    if (atBottom) wrap.scrollTop = wrap.scrollHeight;
    this.chart.add(r);
  }
}
