// What a new user is told first (docs/workbench.md, "A tour"): one short hint per page, and
// the tour's steps read from the docs' own list so the app and the docs never differ.

/** One short hint per page id (shown above the page until the user hides the hints). */
export const PAGE_HINTS: Readonly<Record<string, string>> = {
  workbench: 'Click a trial in the library to open it; Space plays it, Enter marks a boundary, 1–5 label a segment, ? lists every key.',
  compare: 'Every method’s cuts on the open trial, coloured by the interval of the “Score against” set they match; click an interval to seek there.',
  evaluate: 'Press Evaluate to score every method on every trial that has the “Score against” set (paper Table 2 and Fig. 6).',
  sweep: 'Press Run sweep for the mean measures over R × B (paper Fig. 3); click a cell to use its parameters in the workbench.',
  cluster: 'Choose the trials and press Run to cluster their segments (paper §5, Fig. 7); the timeline then colours segments by cluster.',
  live: 'Connect a glove over Web Serial, or start the simulated glove, to record a trial with its online segmentation.',
};

/** The settings key that remembers that the user hid the hints. */
export const HINTS_SETTING = 'hintsHidden';

/** A tour step: its title (the bold start) and its text. */
export interface TourStep {
  title: string;
  text: string;
}

/**
 * The numbered list of the section `## A tour` of `markdown` as steps (`**Title.** text`,
 * continuation lines joined, inline backticks and stars dropped); empty when there is none.
 */
export function tourSteps(markdown: string): TourStep[] {
  const start = markdown.search(/^## A tour\s*$/m);
  if (start < 0) return [];
  const rest = markdown.slice(start).split('\n').slice(1);
  const end = rest.findIndex((l) => l.startsWith('## '));
  const lines = end < 0 ? rest : rest.slice(0, end);
  const items: string[] = [];
  for (const l of lines) {
    const m = /^\d+\.\s+(.*)$/.exec(l);
    if (m) items.push(m[1] ?? '');
    else if (items.length && /^\s{2,}\S/.test(l)) items[items.length - 1] += ` ${l.trim()}`;
  }
  const plain = (t: string) => t.replace(/\*\*|\*|`/g, '').trim();
  return items.map((item) => {
    const m = /^\*\*(.+?)\*\*\s*(.*)$/.exec(item);
    return m ? { title: plain(m[1] ?? ''), text: plain(m[2] ?? '') } : { title: '', text: plain(item) };
  });
}
