// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Files in and out of the studio's pages: a download of what the engine wrote, and files dropped on
// the view (outlined while they are dragged over it).

/** Saves a blob as a file named `name` (the browser's download). */
export function download(blob: Blob, name: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** Calls `open` with the files dropped on `target`. */
export function onFilesDropped(target: HTMLElement, open: (files: File[]) => void): void {
  target.addEventListener('dragover', (ev) => {
    ev.preventDefault();
    target.classList.add('dragging');
  });
  target.addEventListener('dragleave', () => target.classList.remove('dragging'));
  target.addEventListener('drop', (ev) => {
    ev.preventDefault();
    target.classList.remove('dragging');
    open([...(ev.dataTransfer?.files ?? [])]);
  });
}
