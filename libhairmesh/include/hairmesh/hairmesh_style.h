/* SPDX-License-Identifier: Apache-2.0 */
/* libhairmesh C API (C99): styles.
 * Included by hairmesh.h, whose opening comment states the conventions; reference:
 * docs/c-api.md. */
#ifndef HAIRMESH_STYLE_H
#define HAIRMESH_STYLE_H

#include <hairmesh/hairmesh_strands.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Styles (docs/styling.md) -------------------------------------------------------------- */

typedef enum HMStyleKind {
    HM_STYLE_KIND_STYLE = 0,      /* a stack of operations */
    HM_STYLE_KIND_GROUPS = 1,     /* hair groups, each with its own growth and style */
    HM_STYLE_KIND_WISPS = 2,
    HM_STYLE_KIND_CYLINDERS = 3
} HMStyleKind;

/* A style document from JSON text (length bytes; name is used in messages, may be NULL) or a
 * file. HM_ERROR_PARSE messages read "name:line:column: ...". */
HM_API HMStyle hmNewStyleFromJson(HMContext context, const char* text, size_t length,
                                  const char* name);
HM_API HMStyle hmReadStyle(HMContext context, const char* path);
HM_API HMError hmRetainStyle(HMStyle style);
HM_API HMError hmReleaseStyle(HMStyle style);
HM_API HMError hmGetStyleKind(HMStyle style, HMStyleKind* kind);
/* Styles strands in place (STYLE: its operations; GROUPS: each group's style on its strands).
 * The strands need an embedding of this mesh; on error they are left as they were. */
HM_API HMError hmApplyStyle(HMStrands strands, HMMesh mesh, HMStyle style,
                            HMProgressFunction progress, void* progressUserData);
/* Strands for any style document: a style applied to grown strands, hair groups, wisps or
 * cylinders; defaults (may be NULL) give the growth and synthesis options the document omits. */
HM_API HMStrands hmGrowStyledStrands(HMMesh mesh, HMStyle style, const HMGrowArguments* defaults);

/* The styling operations this library knows, from the one table the JSON reader and the
 * validator read (docs/styling.md): a host can list them and their fields without its own copy.
 * Operation i is the one whose C++ StyleOpType is i; its fields are amount first, then those of
 * its type, each with this type's default and the range a style file may give. Names stay
 * valid for the library's lifetime. */
typedef struct HMStyleOperationInfo {
    size_t byteSize;    /* set by the caller: sizeof(HMStyleOperationInfo) */
    const char* name;   /* the JSON "type" */
    size_t fieldCount;  /* for hmGetStyleOperationField */
    int needsFrame;     /* reads the strand's mesh frame */
    int cuts;           /* may shorten strands */
} HMStyleOperationInfo;

typedef struct HMStyleFieldInfo {
    size_t byteSize;    /* set by the caller: sizeof(HMStyleFieldInfo) */
    const char* name;   /* the JSON key */
    double defaultValue;
    double minimum;
    double maximum;
    int isInteger;
} HMStyleFieldInfo;

HM_INLINE void hmInitStyleOperationInfo(HMStyleOperationInfo* i)
{
    i->byteSize = sizeof(HMStyleOperationInfo);
}
HM_INLINE void hmInitStyleFieldInfo(HMStyleFieldInfo* i)
{
    i->byteSize = sizeof(HMStyleFieldInfo);
}

HM_API size_t hmGetStyleOperationCount(void);
HM_API HMError hmGetStyleOperationInfo(size_t operation, HMStyleOperationInfo* info);
HM_API HMError hmGetStyleOperationField(size_t operation, size_t field, HMStyleFieldInfo* info);

#ifdef __cplusplus
}
#endif

#endif /* HAIRMESH_STYLE_H */
