/**
 * The page's modal dialogs, native `<dialog>` elements: focus moves into them, Escape closes
 * them and focus returns to what opened them. Not window.confirm, which blocks the page (and
 * automation) while it is open.
 */

/**
 * Asks before the current run is dropped: resolves true if the reader confirms, false if they
 * keep the current run (the cancel button, Escape).
 */
export function confirmNewRun(text: string): Promise<boolean> {
  const dialog = document.querySelector('#confirm-dialog') as HTMLDialogElement;
  (dialog.querySelector('#confirm-text') as HTMLElement).textContent = text;
  dialog.returnValue = '';
  dialog.showModal();
  (dialog.querySelector('#confirm-yes') as HTMLButtonElement).focus();
  return new Promise((resolve) => dialog.addEventListener('close', () => resolve(dialog.returnValue === 'confirm'), { once: true }));
}

/** Wires the help button to the help dialog. */
export function bindHelp(): void {
  const dialog = document.querySelector('#help-dialog') as HTMLDialogElement;
  document.querySelector('#help-open')!.addEventListener('click', () => dialog.showModal());
}
