/* Test plugin: a module that exports no descriptor. */
int nosymbol_something_else(void);
int nosymbol_something_else(void) { return 42; }
